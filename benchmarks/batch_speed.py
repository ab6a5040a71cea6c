"""CPU time of a whole `rotvis batch` on one core against the time to decode its images.

For the twin's `rig-and-axes` set (the `axes` set with the intrinsics frames that make
it a set of its own: rig, register, pan and tilt shots of four auxiliary cameras and
the main one) and its `full` set, rendered once into build/bench-batch, prints, from
cold (an empty detection cache) and cached (the same run again):
- decode: a plain cv2.imread loop over the set's images;
- detection, each step's own fit, the joint adjustment, and the run in all, measured
  in this process around `core.pipeline.batch.run_batch` with one detection worker;
- the whole `rotvis batch --workers 1` command (interpreter, imports, manifest,
  calibration file written), measured on its child process;
each in CPU seconds (`time.process_time`, `resource.getrusage` of the children: the
machine is shared, so wall time says little) and as a ratio to decoding. The goal of
issue 32: the whole batch from cold at most 2x decoding, detection at most 1.5x.
Then the CPU time of writing one detection into a cache folder that already holds 0,
5,000 and 20,000 entries (a lab's cache grows with every set it detects).

Run: .venv/bin/python benchmarks/batch_speed.py [--sets rig-and-axes,full] [--seed N]
(the first run renders the sets: minutes on 2 cores); `--cache-writes`: that part alone.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from core.formats.imageset import load_imageset  # noqa: E402
from core.jobs import Progress, run_job  # noqa: E402
from core.pipeline.batch import run_batch, split_step_stage, supplied_calibration  # noqa: E402
from core.pipeline.context import RunOptions  # noqa: E402
from core.pipeline.registry import STEPS, has_frames  # noqa: E402

FOLDER = ROOT / "build" / "bench-batch"


def image_set(scenario: str, seed: int) -> Path:
    """The set's folder, rendered by `rotvis simulate` the first time."""
    folder = FOLDER / f"{scenario}-seed{seed}"
    if not (folder / "imageset.yaml").exists():
        subprocess.run([sys.executable, "-m", "app", "simulate", scenario, "-o", str(folder),
                        "--seed", str(seed), "-q"], cwd=ROOT, check=True)
    return folder


def decode_seconds(folder: Path) -> tuple[float, int]:
    """CPU seconds to decode every image of the set in grey, and their number."""
    import cv2  # after core, which sets how numpy's BLAS runs before numpy loads

    paths = sorted((folder / "img").glob("*.png"))
    start = time.process_time()
    for path in paths:
        cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    return time.process_time() - start, len(paths)


def in_process(folder: Path, cache: str) -> dict[str, float]:
    """CPU seconds of run_batch's parts (detection, each step's fit, the adjustment) and
    of the whole, one detection worker."""
    imageset = load_imageset(folder / "imageset.yaml")
    names = [s.name for s in STEPS if has_frames(imageset, s)] + ["joint adjustment"]
    parts: dict[str, float] = defaultdict(float)
    last = [time.process_time(), "loading"]

    def on_progress(progress: Progress) -> None:
        now = time.process_time()
        parts[last[1]] += now - last[0]
        split = split_step_stage(progress.stage)
        number, stage = (split[0], split[2]) if split else (0, progress.stage)
        last[:] = [now, "detection" if "detecting" in stage else names[number - 1]]

    start = time.process_time()
    supplied = supplied_calibration(imageset, None)
    run_job(run_batch(imageset, supplied, None, RunOptions(workers=1, cache_folder=cache)),
            on_progress)
    now = time.process_time()
    parts[last[1]] += now - last[0]
    parts["run_batch in all"] = now - start
    return dict(parts)


def command(folder: Path, cache: str, output: Path) -> float:
    """CPU seconds (user + system) of `rotvis batch --workers 1` on the set, its modules'
    bytecode written, as an installed rotvis has it (an install compiles them; where the
    environment says not to write it, PYTHONDONTWRITEBYTECODE, every run would compile
    them again: the benchmark runs it once first)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([sys.executable, "-m", "app", "batch", str(folder), "-o", str(output),
                    "--workers", "1", "-q"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL,
                   env={**os.environ, "ROTVIS_CACHE_DIR": cache, "PYTHONDONTWRITEBYTECODE": ""})
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def cache_writes() -> None:
    """Print the CPU ms of a detection cache write beside 0, 5,000 and 20,000 entries."""
    import numpy as np

    from core.detection.images import Detection, DetectionCache
    from core.geometry.targets import Target

    target = Target("chessboard", (11, 8), 15.0)
    rng = np.random.default_rng(0)
    detection = Detection("view.png", True, "", (1224, 1025), rng.uniform(0, 1000, (88, 2)),
                          np.arange(88), sigma_scale=np.ones(88))
    print("\ndetection cache write, CPU ms (one entry, 100 written)")
    with tempfile.TemporaryDirectory() as folder:
        cache = DetectionCache(folder)
        for entries in (0, 5000, 20000):
            for k in range(len(os.listdir(folder)), entries):
                Path(folder, f"{k:064x}-{target.key()}-other.json").touch()
            start = time.process_time()
            for k in range(100):
                cache.put(f"{entries + k:064x}", target, detection)
            print(f"  beside {entries:6d} entries: {10 * (time.process_time() - start):.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", default="rig-and-axes,full")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cache-writes", action="store_true",
                        help="the cache writes alone, without a batch")
    args = parser.parse_args()
    if args.cache_writes:
        cache_writes()
        return
    for scenario in args.sets.split(","):
        folder = image_set(scenario, args.seed)
        decode, count = decode_seconds(folder)
        rows: dict[str, dict[str, float]] = defaultdict(dict)
        with tempfile.TemporaryDirectory() as work:
            for run in ("cold", "cached"):
                for name, seconds in in_process(folder, work + "/cache").items():
                    rows[name][run] = seconds
            with tempfile.TemporaryDirectory() as warm_up:  # the bytecode written
                command(folder, warm_up, Path(work) / "calibration-warm-up.yaml")
            with tempfile.TemporaryDirectory() as fresh:
                for run in ("cold", "cached"):
                    rows["rotvis batch (command)"][run] = command(
                        folder, fresh, Path(work) / f"calibration-{run}.yaml")
        print(f"\n{scenario} seed {args.seed}: {count} images, decode {decode:.2f} CPU s "
              f"({1000 * decode / count:.1f} ms an image), one core")
        print(f"{'':28s}{'cold s':>9s}{'x decode':>10s}{'cached s':>10s}{'x decode':>10s}")
        order = ["loading", "detection"] + [n for n in rows if n not in (
            "loading", "detection", "run_batch in all", "rotvis batch (command)")] + [
            "run_batch in all", "rotvis batch (command)"]
        for name in order:
            cold, cached = rows[name].get("cold", 0.0), rows[name].get("cached", 0.0)
            print(f"{name:28s}{cold:9.2f}{cold / decode:10.2f}{cached:10.2f}"
                  f"{cached / decode:10.2f}")
        print(f"goal: the command from cold at most 2x decode (now "
              f"{rows['rotvis batch (command)']['cold'] / decode:.2f}x), detection at most "
              f"1.5x (now {rows['detection']['cold'] / decode:.2f}x)", flush=True)
    cache_writes()


if __name__ == "__main__":
    main()
