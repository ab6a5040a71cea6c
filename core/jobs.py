"""Long jobs as generators: they yield `Progress` and return their result.

A job is cancelled by closing its generator between two yields. The command line
drives jobs with `run_job` and a terminal progress bar; the desktop application
runs the same generators on a worker thread and turns progress into signals.

A job made of parts done one after the other (images taken, then each step's detection
and fit, then the joint adjustment) gives each part its `share` of the whole, so that
one bar (`Progress.fraction`) runs once from 0 to 1 across them all instead of starting
again at every stage; the stage's own count stays in `done` and `total` for the words
beside the bar.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import dataclass, replace
from typing import TypeVar

from core.errors import Cancelled

T = TypeVar("T")
Job = Generator["Progress", None, T]


@dataclass(frozen=True)
class Progress:
    """`done` of `total` units of `stage` are finished; `item` names the last one.
    `span`: the part of the whole job (fractions from its start to its end) that this
    stage covers, the whole job unless a `share` placed it."""

    stage: str
    done: int
    total: int
    item: str = ""
    span: tuple[float, float] = (0.0, 1.0)

    @property
    def fraction(self) -> float:
        """How much of the whole job is done, 0 to 1: the stage's count within its span."""
        start, end = self.span
        part = min(self.done / self.total, 1.0) if self.total > 0 else 0.0
        return start + (end - start) * part


# The shares of the whole that parts of a job take (`share`), as fractions. They weigh
# time roughly, on the simulated rig: what matters is one bar that never goes back.
ACQUIRING = 0.5  # a job that takes its images, then calibrates on them: the images
DETECTING = (0.0, 0.6)  # of a calibration step: the detection in its images
FITTING = (0.6, 1.0)  # of a calibration step: its fits, after the detection


def share(job: Job[T], start: float, end: float) -> Job[T]:
    """`job` as the part of an enclosing job from fraction `start` to `end` of it: each
    of its Progress has its span placed there (nested shares compose). Returns what
    `job` returns; closed, it closes `job`."""
    try:
        while True:
            try:
                progress = next(job)
            except StopIteration as stop:
                return stop.value
            low, high = progress.span
            yield replace(progress, span=(start + (end - start) * low,
                                          start + (end - start) * high))
    finally:
        job.close()


def run_job(job: Job[T], on_progress: Callable[[Progress], None] | None = None,
            should_cancel: Callable[[], bool] | None = None) -> T:
    """Drive `job` to its end and return its result; raise Cancelled when asked to stop.
    An exception in `on_progress` (Ctrl-C, a signal) closes the job before it goes on, so
    that the job's pools and files are cleaned up at once, not when it is collected."""
    while True:
        try:
            progress = next(job)
        except StopIteration as stop:
            return stop.value
        try:
            if on_progress:
                on_progress(progress)
        except BaseException:
            job.close()
            raise
        if should_cancel and should_cancel():
            job.close()
            raise Cancelled("cancelled")
