"""The digital twin's turntable and translation stage as motion controllers: the `sim`
and `sim-stage` drivers.

The turntable's axes "pan" and "tilt" (deg), the stage's "x" and "z" (mm, along the
main camera's own x and z), moving in real time; what the twin's live cameras
(`devices.cameras.twin.TwinLiveCamera`) read to render what they see. Only by explicit
choice: every image set written from them is marked simulated.
"""

from __future__ import annotations

import time

from core.acquisition.motion import AxisLimits, StopLatch, halted_if_left
from core.errors import DeviceError, InputError
from core.messages import say

TURNTABLE = {"pan": AxisLimits(-180.0, 180.0, "deg"), "tilt": AxisLimits(-90.0, 90.0, "deg")}
STAGE = {"x": AxisLimits(-100.0, 100.0, "mm"), "z": AxisLimits(-100.0, 100.0, "mm")}


class SimController:
    """Implements `core.acquisition.motion.MotionController` in this process, no port: `limits` per
    axis, every axis at `velocity` units per second."""

    simulated = True

    def __init__(self, name: str, limits: dict[str, AxisLimits], velocity: float):
        self.name = name
        self._limits = dict(limits)
        self.velocity = velocity
        self._moves = {axis: (0.0, 0.0, 0.0) for axis in limits}  # start, target, since
        self._stops = StopLatch()
        self._moved: list = []  # called after every move, arrived or not

    def _check(self, axis: str) -> None:
        if axis not in self._limits:
            raise InputError(say("no axis {axis!r} (the controller has {axes})", axis=axis,
                                 axes=", ".join(self._limits)), self.name)

    def axes(self) -> list[str]:
        return list(self._limits)

    def limits(self, axis: str) -> AxisLimits:
        self._check(axis)
        return self._limits[axis]

    def position(self, axis: str) -> float:
        self._check(axis)
        start, target, since = self._moves[axis]
        travelled = self.velocity * (time.monotonic() - since)
        if abs(target - start) <= travelled:
            return target
        return start + travelled * (1 if target > start else -1)

    def on_target(self, axis: str) -> bool:
        return self.position(axis) == self._moves[axis][1]

    def place(self, axis: str, value: float) -> None:
        """Stand `axis` at `value` at once, no motion (where the twin's axes were left: a
        restored state); a DeviceError when it is beyond the axis's travel."""
        self.limits(axis).check(self.name, axis, value)
        self._moves[axis] = (float(value), float(value), time.monotonic())

    def on_moved(self, listener) -> None:
        """Call `listener()` (in the moving thread) after every `move_to`, once it returns
        or raises: the axis standing where it arrived, stopped or timed out (unless the
        move was not waited for)."""
        self._moved.append(listener)

    def move_to(self, axis: str, value: float, wait: bool = True,
                timeout_s: float = 60.0) -> float:
        self._stops.check(self.name, axis)
        self.limits(axis).check(self.name, axis, value)
        try:
            return self._move(axis, value, wait, timeout_s)
        finally:
            for listener in self._moved:
                listener()

    def _move(self, axis: str, value: float, wait: bool, timeout_s: float) -> float:
        with halted_if_left(self):
            self._moves[axis] = (self.position(axis), float(value), time.monotonic())
            deadline = time.monotonic() + timeout_s
            while wait:
                arrived = self.on_target(axis)
                self._stops.check(self.name, axis)
                if arrived:
                    break
                if time.monotonic() > deadline:
                    self._halt()
                    raise DeviceError(self.name, say("axis {axis} did not reach {value:g} "
                                                     "within {seconds:g} s", axis=axis,
                                                     value=value, seconds=timeout_s))
                time.sleep(0.005)
            return self.position(axis)

    def home(self, axis: str | None = None, timeout_s: float = 120.0) -> None:
        for name in [axis] if axis else self.axes():
            self.move_to(name, 0.0, timeout_s=timeout_s)

    def stop(self) -> None:
        """Every axis halts where it is, from any thread; none moves again until
        `allow_motion`."""
        self._stops.press()
        self._halt()

    def halt(self) -> None:
        self._halt()

    def in_motion(self) -> list[str]:
        """The axes short of their targets (the twin's own clock tells)."""
        return [axis for axis in self._limits if not self.on_target(axis)]

    def allow_motion(self) -> None:
        self._stops.release()

    def _halt(self) -> None:
        now = time.monotonic()
        self._moves = {axis: (self.position(axis), self.position(axis), now)
                       for axis in self._limits}

    def status(self) -> dict:
        return {"controller": f"{self.name} (simulated)", "axes": {
            axis: {"position": self.position(axis), "on_target": self.on_target(axis),
                   "limits": [travel.low, travel.high], "unit": travel.unit}
            for axis, travel in self._limits.items()}}

    def close(self) -> None:
        """Nothing to release."""


def sim_turntable(port: str = "twin") -> SimController:
    """The twin's turntable: pan and tilt, 180 deg/s."""
    return SimController(f"sim turntable ({port})", TURNTABLE, 180.0)


def sim_stage(port: str = "twin") -> SimController:
    """The twin's translation stage under the main camera: x and z, 200 mm of travel
    each, 50 mm/s."""
    return SimController(f"sim stage ({port})", STAGE, 50.0)
