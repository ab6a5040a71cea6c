"""Progress of long jobs on standard error: a bar on a terminal, a line per stage otherwise."""

from __future__ import annotations

import sys
from typing import TextIO

from core.jobs import Progress


class TerminalProgress:
    """Callable fed with `Progress`; draws on `stream` (standard error by default)."""

    WIDTH = 30

    def __init__(self, stream: TextIO | None = None, enabled: bool = True):
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = self.stream.isatty()
        self._open_line = False

    def __call__(self, progress: Progress) -> None:
        if not self.enabled:
            return
        finished = progress.total and progress.done >= progress.total
        if self.tty:
            filled = int(self.WIDTH * progress.done / progress.total) if progress.total else 0
            bar = "#" * filled + "." * (self.WIDTH - filled)
            item = progress.item[-40:]
            self.stream.write(f"\r{progress.stage} [{bar}] {progress.done}/{progress.total} "
                              f"{item}\033[K")
            self._open_line = True
            if finished:
                self.end_line()
        elif finished:
            self.stream.write(f"{progress.stage}: {progress.done}/{progress.total}\n")
        self.stream.flush()

    def end_line(self) -> None:
        if self._open_line:
            self.stream.write("\n")
            self._open_line = False
