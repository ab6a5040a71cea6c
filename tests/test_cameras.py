"""Camera backends: OpenCV's VideoCapture on a real video file, and what each backend
says when it cannot do something."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from core.errors import DeviceError
from devices.cameras.opencv import OpenCvCamera
from devices.cameras.twin import TwinLiveCamera
from devices.controllers.sim import sim_turntable
from devices.registry import open_camera


def test_a_video_file_through_opencv(tmp_path):
    path = tmp_path / "clip.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 10, (160, 120))
    for k in range(3):
        frame = np.full((120, 160, 3), 40 * (k + 1), np.uint8)
        writer.write(frame)
    writer.release()
    camera = open_camera("main", {"backend": "opencv", "source": str(path)})
    assert camera.image_size() == (160, 120)
    grabs = [camera.grab() for _ in range(3)]
    assert [g.image.ndim for g in grabs] == [2, 2, 2]  # greyscale
    assert grabs[0].image.mean() < grabs[2].image.mean()
    assert grabs[0].timestamp_s <= grabs[2].timestamp_s
    with pytest.raises(DeviceError, match="the grab failed"):
        camera.grab()  # the file has ended
    camera.close()


def test_a_camera_that_cannot_be_opened():
    with pytest.raises(DeviceError, match="cannot open it"):
        OpenCvCamera("/no/such/video.avi")


def test_the_twin_camera_follows_the_turntable():
    turntable = sim_turntable()
    camera = TwinLiveCamera("main", "wall", turntable, {"pan": "pan", "tilt": "tilt"},
                            noise_std=0.0)
    before = camera.grab().image
    turntable.move_to("pan", 3.0)
    after = camera.grab().image
    assert camera.angles() == (3.0, 0.0)
    assert np.abs(before.astype(int) - after.astype(int)).mean() > 5  # the board moved
    camera.set_exposure_ms(20.0)
    assert camera.grab().image.mean() > after.mean()
    with pytest.raises(DeviceError, match="no gain"):
        camera.set_gain(2.0)


def test_every_camera_that_can_be_triggered_can_be_collected_from():
    """`take_shot` triggers each camera that has `trigger()`, then calls its `collect()`:
    every backend that can be triggered has both, beside `grab()`."""
    from devices.cameras.emulated_pylon import TwinFedPylonCamera
    from devices.cameras.genicam import GenicamCamera
    from devices.cameras.pylon import PylonCamera

    for backend in (PylonCamera, TwinFedPylonCamera, GenicamCamera):
        assert callable(getattr(backend, "collect", None)), backend.__name__
        assert callable(getattr(backend, "grab", None)), backend.__name__
