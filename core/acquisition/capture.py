"""What acquisition needs from a camera: the protocol every camera backend in `devices`
implements (OpenCV capture devices, replay of a saved image set, the twin's live
cameras), so that `core.acquisition.sequences` drives any of them.

An industrial (GenICam) camera joins as one more backend: a class with these methods
over the vendor's or Harvester's acquirer (`harvesters` opens any GenTL producer's
.cti file; grab = fetch a buffer, copy it out as a greyscale uint8 array, requeue
it), added to `devices.registry.open_camera` under its name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np


@dataclass(frozen=True, eq=False)
class Grab:
    """One image (H, W) uint8 greyscale and when it was taken (s, `time.time()`)."""

    image: np.ndarray
    timestamp_s: float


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
