"""Progress of long jobs on standard error: a bar on a terminal; otherwise (a log, a pipe)
a line when a stage ends and, while one runs, a line at least every `heartbeat_s`
seconds with its count and how long it has run, so that a log of a long fit shows it
working."""

from __future__ import annotations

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
        self._lock = threading.Lock()
        self._current: Progress | None = None
        self._stage_since = self._said_at = time.monotonic()
        self._stopped = threading.Event()
        self._heartbeat: threading.Thread | None = None

    def __call__(self, progress: Progress) -> None:
        if not self.enabled:
            return
        finished = bool(progress.total) and progress.done >= progress.total
        with self._lock:
            if self.tty:
                self._draw(progress, finished)
            else:
                if self._current is None or progress.stage != self._current.stage:
                    self._stage_since = self._said_at = time.monotonic()
                self._current = None if finished else progress
                if finished:
                    self._say(f"{progress.stage}: {progress.done}/{progress.total}")
                self._beat()
            self.stream.flush()

    def _draw(self, progress: Progress, finished: bool) -> None:
        filled = int(self.WIDTH * progress.done / progress.total) if progress.total else 0
        bar = "#" * filled + "." * (self.WIDTH - filled)
        self.stream.write(f"\r{progress.stage} [{bar}] {progress.done}/{progress.total} "
                          f"{progress.item[-40:]}\033[K")
        self._open_line = True
        if finished:
            self.end_line()

    def _say(self, line: str) -> None:
        self.stream.write(line + "\n")
        self._said_at = time.monotonic()

    def _beat(self) -> None:
        """Start the heartbeat thread (once)."""
        if self._heartbeat is None:
            self._heartbeat = threading.Thread(target=self._beating, name="rotvis-progress",
                                               daemon=True)
            self._heartbeat.start()

    def _beating(self) -> None:
        while not self._stopped.wait(self.heartbeat_s / 4):
            with self._lock:
                now = time.monotonic()
                running = self._current
                if running is not None and now - self._said_at >= self.heartbeat_s:
                    self._say(f"{running.stage}: {running.done}/{running.total} "
                              f"({now - self._stage_since:.0f} s)")
                    self.stream.flush()

    def end_line(self) -> None:
        if self._open_line:
            self.stream.write("\n")
            self._open_line = False

    def close(self) -> None:
        """Stop the heartbeat and end an open line."""
        self._stopped.set()
        if self._heartbeat is not None:
            self._heartbeat.join()
        with self._lock:
            self._current = None
            self.end_line()
