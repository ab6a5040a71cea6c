"""Progress of long jobs on standard error: on a terminal, a bar of the whole job (its
`core.jobs.Progress.fraction`, which runs once from 0 to 1 across the stages) with the
stage's own count beside it; otherwise (a log, a pipe) a line when a stage ends and,
while one runs, a line at least every `heartbeat_s` seconds with its count and how long
it has run, so that a log of a long fit shows it working.

The heartbeat is a timer signal (SIGALRM) handled in the main thread, not a thread: a
thread would make process pools start their workers through a fork server instead of
forking (core.workers), slower, and with a server that outlives a killed command.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from typing import TextIO

from core.jobs import Progress

HEARTBEAT_S = 5.0


class TerminalProgress:
    """Callable fed with `Progress`; draws on `stream` (standard error by default).
    `close` ends its heartbeat."""

    WIDTH = 30

    def __init__(self, stream: TextIO | None = None, enabled: bool = True,
                 heartbeat_s: float = HEARTBEAT_S):
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = self.stream.isatty()
        self.heartbeat_s = heartbeat_s
        self._open_line = False
        self._current: Progress | None = None
        self._stage_since = self._said_at = time.monotonic()
        self._writing = False
        self._previous_handler = None

    def __call__(self, progress: Progress) -> None:
        if not self.enabled:
            return
        finished = bool(progress.total) and progress.done >= progress.total
        self._writing = True
        try:
            if self.tty:
                self._draw(progress, finished)
            else:
                if self._current is None or progress.stage != self._current.stage:
                    self._stage_since = self._said_at = time.monotonic()
                self._current = None if finished else progress
                if finished:
                    self._say(f"{progress.stage}: {progress.done}/{progress.total}")
                self._start_heartbeat()
            self.stream.flush()
        finally:
            self._writing = False

    def _draw(self, progress: Progress, finished: bool) -> None:
        filled = int(self.WIDTH * progress.fraction)
        bar = "#" * filled + "." * (self.WIDTH - filled)
        self.stream.write(f"\r[{bar}] {progress.fraction:4.0%} {progress.stage}: "
                          f"{progress.done}/{progress.total} {progress.item[-40:]}\033[K")
        self._open_line = True
        if finished:
            self.end_line()

    def _say(self, line: str) -> None:
        self.stream.write(line + "\n")
        self._said_at = time.monotonic()

    def _start_heartbeat(self) -> None:
        """Arm the timer (once; only the main thread can take signals)."""
        if (self._previous_handler is not None or not hasattr(signal, "setitimer")
                or threading.current_thread() is not threading.main_thread()):
            return
        self._previous_handler = signal.signal(signal.SIGALRM, self._on_alarm)
        signal.setitimer(signal.ITIMER_REAL, self.heartbeat_s / 4, self.heartbeat_s / 4)

    def _on_alarm(self, signum, frame) -> None:
        running, now = self._current, time.monotonic()
        if running is None or self._writing or now - self._said_at < self.heartbeat_s:
            return
        line = (f"{running.stage}: {running.done}/{running.total} "
                f"({now - self._stage_since:.0f} s)\n")
        try:  # straight to the file: the handler may interrupt a write of the stream's own
            os.write(self.stream.fileno(), line.encode())
        except (AttributeError, OSError, ValueError):  # no file under it (a test's buffer)
            self.stream.write(line)
        self._said_at = now

    def end_line(self) -> None:
        if self._open_line:
            self.stream.write("\n")
            self._open_line = False

    def close(self) -> None:
        """Stop the heartbeat and end an open line."""
        if self._previous_handler is not None:
            signal.setitimer(signal.ITIMER_REAL, 0, 0)
            signal.signal(signal.SIGALRM, self._previous_handler)
            self._previous_handler = None
        self._current = None
        self.end_line()
