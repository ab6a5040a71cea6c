"""An emulated Physik Instrumente controller speaking GCS 2 (as the C-863 and C-884 do),
for tests and demonstrations over a real serial port (a pseudo-terminal, see
`devices.emulators.pty_server`).

What it emulates: `*IDN?`, `SAI?`, `SVO`/`SVO?`, `FRF`/`FRF?`, `MOV`/`MOV?`, `POS?`,
`ONT?`, `ERR?`, `HLT`, `STP` and the single character #24 (stop), `TMN?`/`TMX?`,
`VEL`/`VEL?`; axes that move at their velocity in real time; the error codes a real
controller sets (read and cleared by `ERR?`); multi-line replies (every line but the
last ends with a space). Faults for tests: `mute` (stops answering), `garbage`
(answers nonsense), and the server's `disconnect`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

IDENTITY = "(c)2026 Physik Instrumente (PI) GmbH & Co. KG, C-884.4DC, 0000000000, 2.1.0 (emulated)"

NO_ERROR = 0
PARAMETER_SYNTAX = 1
UNKNOWN_COMMAND = 2
MOVE_WITHOUT_REFERENCE_OR_SERVO = 5
POSITION_OUT_OF_LIMITS = 7
STOPPED_BY_COMMAND = 10
INVALID_AXIS = 15


@dataclass
class EmulatedAxis:
    """One stage: travel (low, high) in its unit, velocity per second."""

    low: float
    high: float
    velocity: float
    servo: bool = False
    referenced: bool = False
    start: float = 0.0  # where the current move started
    target: float = 0.0
    started_at: float = 0.0
    referencing: bool = False

    def position(self, now: float) -> float:
        travelled = self.velocity * max(now - self.started_at, 0.0)
        gap = self.target - self.start
        if abs(gap) <= travelled:
            return self.target
        return self.start + travelled * (1 if gap > 0 else -1)

    def arrived(self, now: float) -> bool:
        return self.position(now) == self.target

    def go(self, target: float, now: float) -> None:
        self.start, self.target, self.started_at = self.position(now), target, now

    def halt(self, now: float) -> None:
        here = self.position(now)
        self.start = self.target = here
        self.referencing = False


def rotation_stages() -> dict[str, EmulatedAxis]:
    """Two rotation stages (pan "1", tilt "2"), degrees, as on a C-884 with M-060s."""
    return {"1": EmulatedAxis(-180.0, 180.0, 90.0), "2": EmulatedAxis(-90.0, 90.0, 90.0)}


@dataclass
class PiGcsEmulator:
    """The controller's state and its answers to lines of GCS 2."""

    axes: dict[str, EmulatedAxis] = field(default_factory=rotation_stages)
    clock: object = time.monotonic
    error: int = NO_ERROR
    mute: bool = False
    garbage: bool = False
    realtime: bytes = b"\x18"  # single characters that act at once, without a line end

    def handle(self, line: str) -> str | None:
        """The reply to one line (with its line ending), or None for a silent command."""
        if self.mute:
            return None
        if self.garbage:
            return "\x15#?!@\xff\n"
        words = line.strip().split()
        if not words:
            return None
        command, arguments = words[0].upper(), words[1:]
        now = self.clock()
        handler = {
            "*IDN?": lambda: IDENTITY, "SAI?": lambda: list(self.axes), "ERR?": self._error,
            "POS?": lambda: self._query(arguments, lambda a: a.position(now)),
            "MOV?": lambda: self._query(arguments, lambda a: a.target),
            "ONT?": lambda: self._query(arguments, lambda a: int(a.arrived(now))),
            "SVO?": lambda: self._query(arguments, lambda a: int(a.servo)),
            "FRF?": lambda: self._query(arguments, lambda a: int(
                a.referenced and not (a.referencing and not a.arrived(now)))),
            "TMN?": lambda: self._query(arguments, lambda a: a.low),
            "TMX?": lambda: self._query(arguments, lambda a: a.high),
            "VEL?": lambda: self._query(arguments, lambda a: a.velocity),
            "SVO": lambda: self._set(arguments, self._servo), "MOV": lambda: self._set(
                arguments, lambda a, v: self._move(a, v, now)),
            "VEL": lambda: self._set(arguments, self._velocity),
            "FRF": lambda: self._each(arguments, lambda a: self._reference(a, now)),
            "HLT": lambda: self._each(arguments, lambda a: self._halt(a, now)),
            "STP": lambda: self._each([], lambda a: self._halt(a, now)),
            "\x18": lambda: self._each([], lambda a: self._halt(a, now)),
        }.get(command)
        if handler is None:
            self._fail(UNKNOWN_COMMAND)
            return None
        reply = handler()
        if reply is None:
            return None
        lines = reply if isinstance(reply, list) else [reply]
        return " \n".join(str(item) for item in lines) + "\n"

    def _fail(self, code: int) -> None:
        if self.error == NO_ERROR:  # the first error stays until it is read
            self.error = code

    def _error(self) -> str:
        code, self.error = self.error, NO_ERROR
        return str(code)

    def _axis(self, name: str) -> EmulatedAxis | None:
        if name not in self.axes:
            self._fail(INVALID_AXIS)
            return None
        return self.axes[name]

    def _query(self, names: list[str], value) -> list[str] | None:
        out = []
        for name in names or list(self.axes):
            axis = self._axis(name)
            if axis is None:
                return None
            reading = value(axis)
            out.append(f"{name}={reading:.6f}" if isinstance(reading, float)
                       else f"{name}={reading}")
        return out

    def _set(self, arguments: list[str], apply) -> None:
        if not arguments or len(arguments) % 2:
            self._fail(PARAMETER_SYNTAX)
            return None
        pairs = list(zip(arguments[::2], arguments[1::2], strict=True))
        try:
            values = [(name, float(text)) for name, text in pairs]
        except ValueError:
            self._fail(PARAMETER_SYNTAX)
            return None
        for name, value in values:
            axis = self._axis(name)
            if axis is not None:
                apply(axis, value)
        return None

    def _each(self, names: list[str], apply) -> None:
        for name in names or list(self.axes):
            axis = self._axis(name)
            if axis is not None:
                apply(axis)
        return None

    def _servo(self, axis: EmulatedAxis, value: float) -> None:
        axis.servo = bool(value)

    def _velocity(self, axis: EmulatedAxis, value: float) -> None:
        if value <= 0:
            self._fail(PARAMETER_SYNTAX)
        else:
            axis.velocity = value

    def _move(self, axis: EmulatedAxis, value: float, now: float) -> None:
        if not axis.servo or not axis.referenced:
            self._fail(MOVE_WITHOUT_REFERENCE_OR_SERVO)
        elif not axis.low <= value <= axis.high:
            self._fail(POSITION_OUT_OF_LIMITS)
        else:
            axis.go(value, now)

    def _reference(self, axis: EmulatedAxis, now: float) -> None:
        if not axis.servo:
            self._fail(MOVE_WITHOUT_REFERENCE_OR_SERVO)
            return
        axis.referenced, axis.referencing = True, True
        axis.go(0.0, now)  # the reference switch sits at 0

    def _halt(self, axis: EmulatedAxis, now: float) -> None:
        axis.halt(now)
        self._fail(STOPPED_BY_COMMAND)  # as a real controller does, moving or not
