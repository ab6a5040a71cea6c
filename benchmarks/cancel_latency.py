"""How soon a calibration stops after a cancel, and how soon its detection shows the
first image done, on the twin's `full` set (seed 1, 252 images; rendered once and kept
with its detections in build/bench-joint, as benchmarks/joint_accuracy.py keeps it).

Printed:
- the first detection stage of the wizard's job without a detection cache, run on a
  thread as the desktop application runs its jobs (its pool's workers then come from a
  fork server): the time from the job's start to its first image done and to its last,
  and its progress events, on a pool of `core.workers.usable_cpus()` workers and on one
  of a worker per image (what os.cpu_count() gives on a machine of many processors of
  which the process has a few);
- for each long fit of the axes wizard's steps (intrinsics, rig, axes, then the joint
  adjustment), the time from a cancel asked `CANCEL_AFTER_S` into the fit's stage to the
  job's Cancelled (the detections cached);
- the longest wait between two progress events of each stage, in a run to the end: the
  longest a cancel can wait there.

Run: .venv/bin/python benchmarks/cancel_latency.py (about two minutes on 2 cores once
the set is rendered; rendering it takes about three).
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.joint_accuracy import FOLDER, full_set  # noqa: E402
from core.errors import Cancelled  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from core.jobs import run_job  # noqa: E402
from core.pipeline.batch import run_batch  # noqa: E402
from core.pipeline.context import RunOptions  # noqa: E402
from core.workers import usable_cpus  # noqa: E402

SEED = 1
WIZARD_STEPS = ["intrinsics", "rig", "axes"]  # the axes wizard's, on a simulated set
FITS = ("fitting the rig", "fitting the axes", "the joint adjustment")
CANCEL_AFTER_S = 0.5


def first_detection(imageset, workers: int) -> tuple[float, float, int, int]:
    """The first detection stage on `workers` processes, no cache, on a thread, stopped at
    its end: (seconds to its first image done, to its last, its images, its events)."""
    events, first, last = [], [], []

    def seen(progress) -> None:
        events.append(progress)
        if progress.done > 0 and not first:
            first.append(time.monotonic() - started)
        if progress.total and progress.done == progress.total:
            last.append(time.monotonic() - started)

    def run() -> None:
        with contextlib.suppress(Cancelled):  # at the stage's end, as asked
            run_job(run_batch(imageset, None, WIZARD_STEPS, RunOptions(workers=workers)),
                    seen, lambda: bool(last))

    thread = threading.Thread(target=run)
    started = time.monotonic()
    thread.start()
    thread.join()
    return first[0], last[0], events[0].total, len(events)


def cancel_latency(imageset, options: RunOptions, fit: str) -> tuple[float, str]:
    """A run of the wizard's steps cancelled `CANCEL_AFTER_S` into the stage `fit`: the
    seconds from the cancel to the job's Cancelled, and the stage it was seen in."""
    asked = threading.Event()
    asked_at, last = [], []

    def ask() -> None:
        asked_at.append(time.monotonic())
        asked.set()

    timer = threading.Timer(CANCEL_AFTER_S, ask)

    def seen(progress) -> None:
        if progress.stage.endswith(fit) and timer.ident is None:  # the fit's first event
            timer.start()
        last[:] = [progress]

    try:
        run_job(run_batch(imageset, None, WIZARD_STEPS, options), seen, asked.is_set)
    except Cancelled:
        return time.monotonic() - asked_at[0], last[0].stage
    raise RuntimeError(f"the run ended before its cancel (no stage {fit!r}?)")


def longest_waits(imageset, options: RunOptions) -> dict[str, float]:
    """A run of the wizard's steps to its end: the longest wait (s) before a progress event
    of each stage."""
    waits: dict[str, float] = {}
    before = [time.monotonic()]

    def seen(progress) -> None:
        now = time.monotonic()
        waits[progress.stage] = max(waits.get(progress.stage, 0.0), now - before[0])
        before[0] = now

    run_job(run_batch(imageset, None, WIZARD_STEPS, options), seen)
    return waits


def main() -> None:
    folder = full_set(SEED)
    imageset = load_imageset(folder / "imageset.yaml")
    cpus = usable_cpus()
    print(f"the full set, seed {SEED}: {len(imageset.frames)} images ({folder}); "
          f"{cpus} usable processor(s)")
    print("\nthe first detection stage, no detection cache:")
    images = len(imageset.frames_of("intrinsics"))
    for workers, what in ((cpus, "usable_cpus()"), (images, "a worker per image")):
        first, last, total, events = first_detection(imageset, workers)
        print(f"  {workers:3d} workers ({what}): first of {total} images done after "
              f"{first:.2f} s, the last after {last:.2f} s; {events} progress events")
    options = RunOptions(cache_folder=str(FOLDER / "cache"), by="benchmarks/cancel_latency.py")
    print(f"\na cancel asked {CANCEL_AFTER_S:g} s into each fit (detections cached):")
    for fit in FITS:
        latency, stage = cancel_latency(imageset, options, fit)
        print(f"  {fit}: Cancelled {latency:.3f} s after the cancel, seen at \"{stage}\"")
    print("\nthe longest wait for a progress event, by stage (a run to the end):")
    for stage, wait in longest_waits(imageset, options).items():
        print(f"  {wait:6.2f} s  {stage}")


if __name__ == "__main__":
    main()
