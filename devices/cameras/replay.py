"""The replay of a saved image set as a camera (`core.acquisition.capture.Camera`)."""

from __future__ import annotations

import time

import numpy as np

from core.acquisition.capture import Grab
from core.errors import DeviceError, InputError
from core.messages import say


class ReplayCamera:
    """The images one camera of a saved image set took, in order, as if live."""

    def __init__(self, imageset: str, camera: str):
        from core.formats.imageset import load_imageset

        self.name = f"replay of {camera} from {imageset}"
        self._set = load_imageset(imageset)
        self._images = [f.image for f in self._set.frames if f.camera == camera]
        if not self._images:
            raise InputError(say("the image set has no frames of camera {camera}", camera=camera),
                             imageset)
        self._next = 0

    def image_size(self) -> tuple[int, int]:
        height, width = self._read(self._images[0]).shape
        return width, height

    def _read(self, image: str) -> np.ndarray:
        """The image as it was saved: uint8, or uint16 from a camera of 10 to 16 bits."""
        from core.detection.images import read_image
        from core.detection.points import NotFound

        try:
            return read_image(self._set.path_of(image))
        except (OSError, NotFound):
            raise DeviceError(self.name, say("cannot read {image}", image=str(image))) from None

    def grab(self) -> Grab:
        if self._next >= len(self._images):
            raise DeviceError(self.name, say("no more images (all {count} replayed)",
                                             count=len(self._images)))
        self._next += 1
        return Grab(self._read(self._images[self._next - 1]), time.time())

    def set_exposure_ms(self, value: float) -> None:
        raise DeviceError(self.name, say("a replay has no exposure to set"))

    def set_gain(self, value: float) -> None:
        raise DeviceError(self.name, say("a replay has no gain to set"))

    def close(self) -> None:
        """Nothing to release."""
