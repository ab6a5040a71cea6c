"""The command line's processes: its pool workers never outlive it, SIGTERM and SIGHUP end
it as Ctrl-C does, and an interrupted `rotvis simulate` leaves its folder as it was.

Real processes and real signals: each test starts `rotvis` (python -m app) in a
subprocess, waits until its pool's workers are at work, and kills or signals it."""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc (Linux)")

ROOT = Path(__file__).resolve().parents[1]
RENDER = ["simulate", "offset", "--seed", "4", "--workers", "2"]
SIGNAL_ENDS_WITHIN_S = 1.0  # issue 31: a signal ends every command within a second


def _children(pid: int) -> list[int]:
    """The processes whose parent is `pid` (from /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _pool_workers(pid: int) -> list[int]:
    """The live pool workers of process `pid`: its descendants with none of their own
    (the fork server that starts them is their parent where there is one), but for
    multiprocessing's resource tracker."""
    found, below = [], _children(pid)
    while below:
        child = below.pop()
        grandchildren = _children(child)
        below.extend(grandchildren)
        try:
            command = Path(f"/proc/{child}/cmdline").read_bytes()
        except OSError:
            continue
        if not grandchildren and b"resource_tracker" not in command and _alive(child):
            found.append(child)
    return found


def _started(args: list[str], tmp_path: Path) -> tuple[subprocess.Popen, list[int]]:
    """`rotvis ARGS` running, with at least two pool workers at work."""
    process = subprocess.Popen([sys.executable, "-m", "app", *args], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        workers = _pool_workers(process.pid)
        if len(workers) >= 2:
            time.sleep(1.0)  # at work: rendering
            return process, workers
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    process.kill()
    pytest.fail("no workers started within 60 s")


def _all_gone(pids: list[int], within_s: float = 5.0) -> bool:
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        if not any(_alive(p) for p in pids):
            return True
        time.sleep(0.05)
    return False


def _digest(folder: Path) -> str:
    digest = hashlib.sha256()
    for path in sorted(folder.rglob("*")):
        digest.update(str(path.relative_to(folder)).encode())
        if path.is_file():
            digest.update(path.read_bytes())
    return digest.hexdigest()


def test_workers_die_with_a_killed_command_and_its_output_closes(tmp_path):
    """kill -9 of the command: its workers end, so `$(rotvis ...)` returns (they had lived
    on for minutes holding its standard output)."""
    process, workers = _started([*RENDER, "-o", str(tmp_path / "set")], tmp_path)
    process.kill()
    started = time.monotonic()
    process.communicate(timeout=10)  # the pipe closes once no worker holds it
    assert time.monotonic() - started < 5
    assert _all_gone(workers)
    assert not (tmp_path / "set").exists()  # rendered aside, never swapped in


@pytest.mark.parametrize("signal_number", [signal.SIGTERM, signal.SIGHUP])
def test_a_terminated_simulate_leaves_the_old_set_whole(tmp_path, signal_number):
    from app.cli.main import main

    folder = tmp_path / "set"
    assert main(["simulate", "offset", "--seed", "3", "--sweep=-2:2:2", "-o", str(folder),
                 "-q"]) == 0
    before = _digest(folder)
    process, workers = _started([*RENDER, "-o", str(folder)], tmp_path)
    signalled = time.monotonic()
    process.send_signal(signal_number)
    try:
        _, err = process.communicate(timeout=120)  # the output closes: the workers are gone
    except subprocess.TimeoutExpired:
        process.kill()  # its workers die with it
        raise
    assert time.monotonic() - signalled <= SIGNAL_ENDS_WITHIN_S, err  # a chunk: seconds
    assert process.returncode == 1
    assert err.strip().splitlines()[-1].startswith("rotvis: interrupted")
    assert _all_gone(workers)
    assert _digest(folder) == before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".set.")] == []


def test_what_a_killed_writer_left_is_removed_by_the_next_one(tmp_path):
    from core.files import write_atomically

    out = tmp_path / "out.yaml"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    left = tmp_path / f".out.yaml.{dead}.abc123.yaml"
    left.write_text("half")
    mine = tmp_path / f".out.yaml.{os.getpid()}.def456.yaml"  # a live writer's
    mine.write_text("being written")
    write_atomically(out, "whole")
    assert out.read_text() == "whole" and not left.exists() and mine.exists()


def test_what_killed_writers_left_in_the_detection_cache_is_removed_by_its_next_write(
        tmp_path):
    """The cache does not look for a write's own leftovers at every write (that listed the
    whole cache each time): its first write in a process removes those of every entry."""
    import numpy as np

    from core.detection.images import Detection, DetectionCache
    from core.geometry.targets import Target

    cache_folder = tmp_path / "cache"
    cache_folder.mkdir()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    entry = f"{'1' * 64}-abc-v12-c2.json"
    left = [cache_folder / f".{entry}.{dead}.abc123.json",
            cache_folder / f".{'2' * 64}-abc-v12-c2.json.{dead}.def_45.json"]
    mine = cache_folder / f".{entry}.{os.getpid()}.ghi789.json"  # a live writer's
    for path in [*left, mine]:
        path.write_text("half")
    board = Target("chessboard", (3, 2), 10.0)
    DetectionCache(cache_folder).put("3" * 64, board, Detection(
        "view.png", True, "", (64, 48), np.zeros((6, 2)), np.arange(6)))
    assert not any(path.exists() for path in left) and mine.exists()
    assert DetectionCache(cache_folder).get("3" * 64, board, "view.png").found


def test_a_killed_worker_is_said_in_one_line_and_nothing_is_written(tmp_path):
    """A render worker killed (as the kernel's out-of-memory killer would): the command
    ends with one line saying a worker process ended and what may have done it, not
    concurrent.futures' BrokenProcessPool trace; the set is not swapped in."""
    process, workers = _started([*RENDER, "-o", str(tmp_path / "set")], tmp_path)
    os.kill(workers[0], signal.SIGKILL)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 1
    assert err.strip().splitlines()[-1].startswith(
        "rotvis: error: a worker process ended before its task was done"), err
    assert "Traceback" not in err
    assert not (tmp_path / "set").exists()


def test_a_script_without_a_main_guard_is_told_to_add_one(tmp_path):
    """A script of the user's that starts rotvis's detection workers (after loading
    OpenCV, so by a fork server, which imports the script again in each worker) without
    `if __name__ == "__main__":` gets rotvis's sentence saying so."""
    import cv2
    import numpy as np

    from core.twin.poses import board_views
    from core.twin.render import Renderer
    from tests.test_detection import CHESSBOARD, SMALL

    rng = np.random.default_rng(1)
    for k, pose in enumerate(board_views(SMALL, CHESSBOARD, 2, rng)):
        cv2.imwrite(str(tmp_path / f"v{k}.png"), Renderer(SMALL).render(CHESSBOARD, *pose))
    script = tmp_path / "unguarded.py"
    script.write_text(
        "import cv2\n"
        "from core.detection.images import detect_files\n"
        "from core.geometry.targets import Target\n"
        "from core.jobs import run_job\n"
        "board = Target('chessboard', (11, 8), 20.0)\n"
        "run_job(detect_files([(p, board, p) for p in ('v0.png', 'v1.png')], workers=2))\n")
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode != 0
    assert 'keeps its own work under if __name__ == "__main__":' in done.stderr, done.stderr


@pytest.mark.parametrize("asked, threads", [(None, 1), ("2", 2)])
def test_opencv_and_blas_run_on_one_thread_unless_the_user_asks_otherwise(asked, threads):
    """rotvis's processes (and the pool workers they start) run OpenCV and OpenBLAS on
    one thread each, set by `core` before either loads: their threads spin more than they
    share on rotvis's images and matrices; a user's own setting is kept."""
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("OPENCV_FOR_THREADS_NUM", "OPENBLAS_NUM_THREADS")}
    if asked:
        environment["OPENCV_FOR_THREADS_NUM"] = asked
    shown = subprocess.run(
        [sys.executable, "-c", "import core, cv2, os; "
         "print(cv2.getNumThreads(), os.environ['OPENBLAS_NUM_THREADS'])"],
        cwd=ROOT, env=environment, capture_output=True, text=True, check=True).stdout.split()
    assert shown == [str(threads), "1"]
