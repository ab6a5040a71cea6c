"""The digital twin's turntable as a motion controller: the `sim` driver.

Axes "pan" and "tilt" in degrees, moving in real time at `velocity_deg_s`; what the
twin's live cameras (`devices.cameras.TwinLiveCamera`) read to render what they see.
Only by explicit choice: every image set written from it is marked simulated.
"""

from __future__ import annotations

import time

from core.errors import DeviceError, InputError
from core.motion import AxisLimits

LIMITS = {"pan": AxisLimits(-180.0, 180.0, "deg"), "tilt": AxisLimits(-90.0, 90.0, "deg")}


class SimTurntable:
    """Implements `core.motion.MotionController` in this process, no port."""

    simulated = True

    def __init__(self, port: str = "twin", *, velocity_deg_s: float = 180.0):
        self.name = f"sim ({port})"
        self.velocity_deg_s = velocity_deg_s
        self._moves = {axis: (0.0, 0.0, 0.0) for axis in LIMITS}  # start, target, since

    def _check(self, axis: str) -> None:
        if axis not in LIMITS:
            raise DeviceError(self.name, f"no axis {axis!r} (it has pan, tilt)")

    def axes(self) -> list[str]:
        return list(LIMITS)

    def limits(self, axis: str) -> AxisLimits:
        self._check(axis)
        return LIMITS[axis]

    def position(self, axis: str) -> float:
        self._check(axis)
        start, target, since = self._moves[axis]
        travelled = self.velocity_deg_s * (time.monotonic() - since)
        if abs(target - start) <= travelled:
            return target
        return start + travelled * (1 if target > start else -1)

    def on_target(self, axis: str) -> bool:
        return self.position(axis) == self._moves[axis][1]

    def move_to(self, axis: str, value: float, wait: bool = True,
                timeout_s: float = 60.0) -> float:
        travel = self.limits(axis)
        if not travel.contains(value):
            raise InputError(f"axis {axis}: {value:g} deg is past its limits ({travel.low:g} "
                             f"to {travel.high:g} deg); nothing moved", self.name)
        self._moves[axis] = (self.position(axis), float(value), time.monotonic())
        deadline = time.monotonic() + timeout_s
        while wait and not self.on_target(axis):
            if time.monotonic() > deadline:
                self.stop()
                raise DeviceError(self.name, f"axis {axis} did not reach {value:g} within "
                                  f"{timeout_s:g} s")
            time.sleep(0.005)
        return self.position(axis)

    def home(self, axis: str | None = None, timeout_s: float = 120.0) -> None:
        for name in [axis] if axis else self.axes():
            self.move_to(name, 0.0, timeout_s=timeout_s)

    def stop(self) -> None:
        now = time.monotonic()
        self._moves = {axis: (self.position(axis), self.position(axis), now)
                       for axis in LIMITS}

    def status(self) -> dict:
        return {"controller": "the digital twin's turntable (simulated)", "axes": {
            axis: {"position": self.position(axis), "on_target": self.on_target(axis),
                   "limits": [LIMITS[axis].low, LIMITS[axis].high], "unit": "deg"}
            for axis in LIMITS}}

    def close(self) -> None:
        """Nothing to release."""
