"""Process pools whose workers never outlive the command that started them.

A worker of a plain pool lives on when its parent is killed (SIGKILL, or a crash): it
waits on its task queue for ever, holding the parent's standard output open, so that
`$(rotvis batch ...)` or `rotvis batch ... | tee log` never returns (seen alive after
eight minutes). Here every worker ends with its parent: on Linux the kernel kills it
when the process that started it ends (PR_SET_PDEATHSIG; under a fork server that is
the server, which ends with rotvis), and on every POSIX system a watchdog thread in the
worker ends it within a second of rotvis's end.

`usable_cpus` counts the processors rotvis may use, the most workers worth starting:
with more (os.cpu_count() counts the machine's, not a container's share of it), all of
them work at once on the few processors there are, and every image of a detection is
done at about the same time, late, instead of one after the other (61 workers on 2 processors:
the first of 72 five-megapixel images done after 8 s instead of 0.5 s, the last after
13 s instead of 7 s).
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

from core.errors import WorkerLost
from core.messages import say

WATCH_S = 1.0  # how often a worker looks whether rotvis is still there
PR_SET_PDEATHSIG = 1  # prctl(2)
CGROUP = Path("/sys/fs/cgroup")


def usable_cpus(cgroup: Path = CGROUP) -> int:
    """How many processors this process may keep busy: those it may run on (its affinity),
    fewer under the CPU quota of the control group mounted at `cgroup` (a container's
    share of the machine), at least one."""
    try:
        count = len(os.sched_getaffinity(0))
    except AttributeError:  # not on this system (Windows, macOS)
        count = os.cpu_count() or 1
    quota = _cpu_quota(cgroup)
    if quota is not None:
        count = min(count, math.ceil(quota))
    return max(count, 1)


def _cpu_quota(cgroup: Path) -> float | None:
    """The processors' worth of time a period that the control group allows (cgroup v2's
    cpu.max, v1's cpu.cfs_quota_us over cpu.cfs_period_us); None without a limit."""
    try:
        quota, period = (cgroup / "cpu.max").read_text().split()
    except (OSError, ValueError):
        try:
            quota = (cgroup / "cpu" / "cpu.cfs_quota_us").read_text().strip()
            period = (cgroup / "cpu" / "cpu.cfs_period_us").read_text().strip()
        except OSError:
            return None
    if quota in ("max", "-1"):
        return None
    try:
        return int(quota) / int(period)
    except (ValueError, ZeroDivisionError):
        return None


def process_pool_context():
    """How to start the pool's processes. Forking is instant (0.75 s against 1.5 s with a
    fork server for 24 five-megapixel images) but only safe while this process runs no
    other thread, OpenCV's own pool of native threads included (which threading does not
    count: a forked worker waited for ever in checkChessboard on a mutex that one of the
    parent's OpenCV threads had held, in a test worker that had detected in-process
    before), so only before this process has loaded OpenCV. Otherwise (the desktop
    application runs jobs on worker threads; a process that has used OpenCV) a fork
    server that has imported the detector starts them (spawn where there is none)."""
    import multiprocessing

    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1 and "cv2" not in sys.modules:
        return multiprocessing.get_context("fork")
    if "forkserver" in methods:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["core.detection.images"])
        return context
    return multiprocessing.get_context("spawn")


class WorkerPool(ProcessPoolExecutor):
    """A process pool left by an exception (Ctrl-C, SIGTERM or SIGHUP made one, a
    cancelled job's GeneratorExit, an error) at once: its workers are killed where they
    are instead of waited for (a chunk of renders under way took more than 30 s on 2
    cores), its queued tasks cancelled. Left normally, it ends as any pool, its tasks
    done. A worker that ended on its own (killed, or unable to start) is WorkerLost,
    saying what may have done it, instead of concurrent.futures' BrokenProcessPool."""

    def __exit__(self, kind, error, trace):
        if kind is None:
            self.shutdown(wait=True)
            return False
        self.stop()
        if issubclass(kind, BrokenProcessPool):
            raise WorkerLost(say(
                "a worker process ended before its task was done: it was killed (out of "
                "memory, or by a signal) or could not start (a script that runs rotvis's "
                "workers keeps its own work under if __name__ == \"__main__\":)")) from error
        return False

    def stop(self) -> None:
        """Kill the workers now and reap them; the tasks not done are given up."""
        for process in list((self._processes or {}).values()):  # 3.14: kill_workers()
            process.kill()
        self.shutdown(wait=True, cancel_futures=True)


def worker_pool(workers: int) -> WorkerPool:
    """A pool of `workers` processes that end when this process ends, however it ends,
    and at once when the `with` block around it ends by an exception (`WorkerPool`)."""
    return WorkerPool(workers, mp_context=process_pool_context(),
                      initializer=_die_with, initargs=(os.getpid(),))


def _die_with(parent: int) -> None:
    """In a new worker: end it when process `parent` ends."""
    if os.name != "posix":
        return  # Windows ends a job's processes with it; os.kill(pid, 0) is no probe there
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        with contextlib.suppress(OSError, AttributeError):  # the watchdog still ends it
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    threading.Thread(target=_watch, args=(parent, os.getppid()), name="rotvis-parent-watch",
                     daemon=True).start()


def _watch(parent: int, started_by: int) -> None:
    """End this worker once `parent` (rotvis) is gone or the process that started it
    (rotvis, or the fork server) has ended and left it to another."""
    while True:
        time.sleep(WATCH_S)
        if os.getppid() != started_by or not process_running(parent):
            os._exit(1)


def process_running(pid: int) -> bool:
    """Whether process `pid` runs: a zombie does not (a killed rotvis stays one while
    its caller reads its output to the end, which the workers would hold open)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: it runs
        return True
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True  # no /proc (not Linux): kill's answer stands
