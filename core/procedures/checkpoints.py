"""Long fits that the job running them can stop part way.

A long fit takes a `checkpoint`: a function it calls before each evaluation of its
residuals (the joint adjustment's covariance: of each image's score), through `checked`;
there the job running it may report progress and may stop it.
`fit_job` runs such a fit as a job (`core.jobs`) that yields a `Progress` at every
checkpoint, so that `core.jobs.run_job` sees a cancel within one evaluation instead of
at the end of the fit.

A generator yields only from its own frames, and a fit's loop is often scipy's, so the
fit runs on a thread of its own in step with the job: at a checkpoint the fit waits
while the job yields, and goes on when the job is resumed; when the job is closed
instead (cancelled), the checkpoint raises `core.errors.Cancelled` in the fit, which
ends there, and the job returns once the fit's thread has ended. Only one of the two
runs at any time: the fit computes exactly what it computes when called directly.
"""

from __future__ import annotations

import contextvars
import threading
from collections.abc import Callable
from typing import TypeVar

from core.errors import Cancelled
from core.jobs import Job, Progress

T = TypeVar("T")
Checkpoint = Callable[[], None]


def checked(function: Callable[..., T], checkpoint: Checkpoint | None) -> Callable[..., T]:
    """`function` passing `checkpoint` before each call (`function` itself without one)."""
    if checkpoint is None:
        return function

    def after_the_checkpoint(*args, **kwargs):
        checkpoint()
        return function(*args, **kwargs)

    return after_the_checkpoint


def fit_job(stage: str, fit: Callable[..., T], *args, **kwargs) -> Job[T]:
    """`fit(*args, checkpoint=..., **kwargs)` as a job: Progress(stage, 0, 1) at each of
    its checkpoints; returns what the fit returns, raises what it raises. Closed, it stops
    the fit at its next checkpoint and returns once the fit has ended."""
    turns = _Turns()
    thread = threading.Thread(  # in the caller's context (numpy's error state, say)
        target=contextvars.copy_context().run, args=(turns.run, fit, args, kwargs),
        name="rotvis-fit", daemon=True)
    thread.start()
    try:
        while turns.wait_for_the_fit():
            yield Progress(stage, 0, 1)
            turns.resume_the_fit()
    finally:
        turns.stop_the_fit()
        thread.join()
    return turns.outcome()


class _Turns:
    """Whose turn it is, the fit's (on its thread) or the job's, and how the fit ended."""

    def __init__(self):
        self._fits_turn = threading.Semaphore(0)
        self._jobs_turn = threading.Semaphore(0)
        self._stopping = False
        self._ended = False
        self._value = self._error = None

    def run(self, fit: Callable, args: tuple, kwargs: dict) -> None:
        """The fit's thread: the fit, then the turn back to the job for good."""
        try:
            self._value = fit(*args, checkpoint=self.checkpoint, **kwargs)
        except BaseException as error:  # the job raises it
            self._error = error
        finally:
            self._ended = True
            self._jobs_turn.release()

    def checkpoint(self) -> None:
        """The fit's checkpoint: the job's turn until it resumes the fit; Cancelled when it
        stops it (at once once stopping: a fit that caught it ends at its next one)."""
        if not self._stopping:
            self._jobs_turn.release()
            self._fits_turn.acquire()
        if self._stopping:
            raise Cancelled("cancelled")

    def wait_for_the_fit(self) -> bool:
        """The job's turn again: True at a checkpoint, False once the fit has ended."""
        self._jobs_turn.acquire()
        return not self._ended

    def resume_the_fit(self) -> None:
        self._fits_turn.release()

    def stop_the_fit(self) -> None:
        """Let the fit go on to its end, raising Cancelled at its next checkpoint."""
        self._stopping = True
        self._fits_turn.release()

    def outcome(self):
        """What the fit returned; its exception raised."""
        if self._error is not None:
            raise self._error
        return self._value
