"""What acquisition needs from a camera: the protocol every camera backend in `devices`
implements (OpenCV capture devices, replay of a saved image set, the twin's live
cameras, GenICam cameras through pylon or a GenTL producer), so that
`core.acquisition.sequences` drives any of them, and `take_shot`: every camera of a
shot at one instant.

A camera that can be triggered (an industrial camera) has `trigger()` and `collect()`
as well as `grab()` (which is the two of them): `take_shot` triggers every such camera
of the shot first, then collects each one's frame, so that all of them expose at the
same turntable reading.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from core.errors import DeviceError
from core.messages import say


@dataclass(frozen=True, eq=False)
class Grab:
    """One greyscale image (H, W), uint8, or uint16 for a camera of 10 to 16 bits (its
    values scaled to the whole 16-bit range), and when it was taken: `timestamp_s` on
    this computer's clock (s, `time.time()`), `camera_timestamp_ns` and `frame_counter`
    the camera's own (its clock's ticks in ns, its count of frames), when it has them."""

    image: np.ndarray
    timestamp_s: float
    camera_timestamp_ns: int | None = None
    frame_counter: int | None = None


class Camera(Protocol):
    name: str  # backend and source, for messages

    def image_size(self) -> tuple[int, int]:
        """(width, height) in pixels."""

    def grab(self) -> Grab:
        """The next image; DeviceError when the camera fails to give one."""

    def set_exposure_ms(self, value: float) -> None:
        """DeviceError when the backend has no exposure control."""

    def set_gain(self, value: float) -> None:
        """DeviceError when the backend has no gain control."""

    def close(self) -> None: ...


class MissedFrame(DeviceError):
    """A triggered camera's frame did not come within its timeout, or came broken (an
    incomplete buffer): worth one more trigger."""


def take_shot(cameras: dict[str, Camera]) -> dict[str, Grab]:
    """One frame of every camera, at one instant: each camera that has `trigger()` is
    triggered first, all of them, then every camera's frame is collected (a camera
    without a trigger grabs its next frame then). A frame missed (`MissedFrame`) is
    triggered for once more; missed again, DeviceError naming the camera."""
    triggered = [name for name, camera in cameras.items() if hasattr(camera, "trigger")]
    for name in triggered:
        cameras[name].trigger()
    grabs = {}
    for name, camera in cameras.items():
        if name not in triggered:
            grabs[name] = camera.grab()
            continue
        try:
            grabs[name] = camera.collect()
        except MissedFrame as first:
            camera.trigger()
            try:
                grabs[name] = camera.collect()
            except MissedFrame as again:
                raise DeviceError(again.device, say("no frame twice in a row: {reason}",
                                                    reason=again.sentence)) from first
    return grabs
