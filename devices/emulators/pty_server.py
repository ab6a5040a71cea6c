"""An emulated device served on a pseudo-terminal: a real serial port for drivers, tests
and demonstrations (`rotvis device emulate`), with no hardware.

The emulator answers lines (`handle(line) -> reply or None`); bytes in its `realtime`
set act at once, without a line end (GRBL's `?`, PI's #24). `disconnect()` hangs the
port up, as a pulled cable does.
"""

from __future__ import annotations

import contextlib
import os
import select
import threading
import tty


class PtyServer:
    """Serves `emulator` on a new pseudo-terminal until `close()`; `port` is its path."""

    def __init__(self, emulator):
        self.emulator = emulator
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)  # no echo, no line editing: bytes pass as they are
        self.port = os.ttyname(self._slave)
        self._running = True
        self._thread = threading.Thread(target=self._serve, name=f"emulator {self.port}",
                                        daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        pending = b""
        while self._running:
            try:
                ready, _, _ = select.select([self._master], [], [], 0.05)
                if not ready:
                    continue
                data = os.read(self._master, 4096)
            except OSError:
                return  # hung up
            for byte in data:
                char = bytes([byte])
                if char in self.emulator.realtime:
                    self._reply(self.emulator.handle(char.decode("latin-1")))
                elif char == b"\n":
                    self._reply(self.emulator.handle(pending.decode("ascii", "replace")))
                    pending = b""
                elif char != b"\r":
                    pending += char

    def _reply(self, text: str | None) -> None:
        if text and self._running:
            try:
                os.write(self._master, text.encode("latin-1"))
            except OSError:
                self._running = False

    def disconnect(self) -> None:
        """Hang up: the driver's next read or write fails, as with a pulled cable."""
        self._running = False
        self._thread.join(timeout=1.0)
        for fd in (self._master, self._slave):
            with contextlib.suppress(OSError):  # already closed
                os.close(fd)
        self._master = self._slave = -1

    def close(self) -> None:
        if self._master != -1:
            self.disconnect()

    def __enter__(self) -> PtyServer:
        return self

    def __exit__(self, *_exc) -> None:
        self.close()
