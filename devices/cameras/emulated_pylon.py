"""pylon's camera emulator shown the digital twin: before every frame, the twin's camera
renders its target at the turntable's current readings, and the emulated Basler camera
sends that image through the real pylon API (trigger, grab, pixel format). The
simulated rig served through emulated cameras; its images are simulated."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from core.acquisition.capture import Grab
from core.errors import DeviceError
from core.messages import say


class TwinFedPylonCamera:
    """`pylon_camera` (a `devices.cameras.pylon.PylonCamera` on the emulator, shared by the
    feeds of its targets) shown what `twin_camera` (a `devices.cameras.twin.TwinLiveCamera`
    of one target, or the twin's operator holding a board up) renders."""

    def __init__(self, pylon_camera, twin_camera):
        self.pylon, self.twin = pylon_camera, twin_camera
        self.name = f"{pylon_camera.name} fed by the {twin_camera.name}"
        self._folder = tempfile.TemporaryDirectory(prefix="rotvis-camemu-")
        self._file = Path(self._folder.name) / "frame.tiff"

    def image_size(self) -> tuple[int, int]:
        return self.twin.image_size()

    def trigger(self) -> None:
        """Render the twin now, hand the emulator the image, trigger the frame."""
        import cv2

        image = self.twin.grab().image
        if self.pylon.bits > 8:  # a 16-bit file: the emulator scales it to its format
            image = image.astype(np.uint16) * 257
        # uncompressed: a PNG's compression costs as much as the render (25 ms)
        if not cv2.imwrite(str(self._file), image, [cv2.IMWRITE_TIFF_COMPRESSION, 1]):
            raise DeviceError(self.name, say("cannot write the emulator's image file {path}",
                                             path=self._file))
        self.pylon.serve_image_file(self._file)
        self.pylon.trigger()

    def collect(self) -> Grab:
        return self.pylon.collect()

    def grab(self) -> Grab:
        self.trigger()
        return self.collect()

    def set_exposure_ms(self, value: float) -> None:
        self.pylon.set_exposure_ms(value)

    def set_gain(self, value: float) -> None:
        self.pylon.set_gain(value)

    def close(self) -> None:
        """The feed's file goes; the pylon camera stays open for its other feeds (its
        owner, `devices.registry.SequenceCameras`, closes it)."""
        self._folder.cleanup()
