"""Camera backends (`core.capture.Camera`): OpenCV capture devices, replay of a saved
image set, and the digital twin's cameras rendering live at the turntable's angles.

`open_camera` builds one from a sequence file's entry.
"""

from __future__ import annotations

import time

import numpy as np

from core.capture import Grab
from core.errors import DeviceError, InputError


class OpenCvCamera:
    """cv2.VideoCapture: a device index ("0"), a stream URL or a video file."""

    def __init__(self, source: str):
        import cv2

        self.name = f"opencv camera {source}"
        self._capture = cv2.VideoCapture(int(source) if str(source).isdigit() else source)
        if not self._capture.isOpened():
            raise DeviceError(self.name, "cannot open it (no such device, stream or file)")

    def image_size(self) -> tuple[int, int]:
        import cv2

        return (int(self._capture.get(cv2.CAP_PROP_FRAME_WIDTH)),
                int(self._capture.get(cv2.CAP_PROP_FRAME_HEIGHT)))

    def grab(self) -> Grab:
        import cv2

        ok, frame = self._capture.read()
        if not ok or frame is None:
            raise DeviceError(self.name, "the grab failed (no frame came)")
        grey = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY) if frame.ndim == 3 else frame
        return Grab(grey, time.time())

    def _set(self, prop: int, value: float, what: str) -> None:
        if not self._capture.set(prop, value):
            raise DeviceError(self.name, f"it does not let its {what} be set")

    def set_exposure_ms(self, value: float) -> None:
        import cv2

        self._set(cv2.CAP_PROP_EXPOSURE, value, "exposure")

    def set_gain(self, value: float) -> None:
        import cv2

        self._set(cv2.CAP_PROP_GAIN, value, "gain")

    def close(self) -> None:
        self._capture.release()


class ReplayCamera:
    """The images one camera of a saved image set took, in order, as if live."""

    def __init__(self, imageset: str, camera: str):
        from core.imageset import load_imageset

        self.name = f"replay of {camera} from {imageset}"
        self._set = load_imageset(imageset)
        self._images = [f.image for f in self._set.frames if f.camera == camera]
        if not self._images:
            raise InputError(f"the image set has no frames of camera {camera}", imageset)
        self._next = 0

    def image_size(self) -> tuple[int, int]:
        height, width = self._read(self._images[0]).shape
        return width, height

    def _read(self, image: str) -> np.ndarray:
        import cv2

        grey = cv2.imread(str(self._set.path_of(image)), cv2.IMREAD_GRAYSCALE)
        if grey is None:
            raise DeviceError(self.name, f"cannot read {image}")
        return grey

    def grab(self) -> Grab:
        if self._next >= len(self._images):
            raise DeviceError(self.name, f"no more images (all {len(self._images)} replayed)")
        self._next += 1
        return Grab(self._read(self._images[self._next - 1]), time.time())

    def set_exposure_ms(self, value: float) -> None:
        raise DeviceError(self.name, "a replay has no exposure to set")

    def set_gain(self, value: float) -> None:
        raise DeviceError(self.name, "a replay has no gain to set")

    def close(self) -> None:
        """Nothing to release."""


class TwinLiveCamera:
    """One of the twin's cameras, rendering `target` as it stands at the turntable's
    current angles (read from `turntable`, any motion controller, and its `axes`
    mapping of pan and tilt to the controller's axis names). With a `stage` (a motion
    controller whose axes `stage_axes` maps from the camera's own "x", "y", "z", mm)
    the camera sits moved by the stage's positions along its own axes."""

    def __init__(self, camera: str, target: str, turntable, axes: dict[str, str],
                 rig=None, noise_std: float = 1.5, blur_sigma_px: float = 0.6, seed: int = 0,
                 stage=None, stage_axes: dict[str, str] | None = None):
        from core.twin.rig import default_rig

        self.rig = rig or default_rig()
        if camera not in self.rig.cameras:
            raise InputError(f"the rig has no camera {camera!r} (it has "
                             f"{', '.join(self.rig.cameras)})")
        if target not in self.rig.targets:
            raise InputError(f"the rig has no target {target!r} (it has "
                             f"{', '.join(self.rig.targets)})")
        self.name = f"twin camera {camera}"
        self.camera, self.target = camera, target
        self.turntable, self.axes = turntable, axes
        self.stage, self.stage_axes = stage, stage_axes or {}
        self.noise_std, self.blur_sigma_px = noise_std, blur_sigma_px
        self._rng = np.random.default_rng(seed)
        self._renderer = None  # prepared at the first grab (seconds), on the grabbing thread
        self.exposure = 1.0

    def image_size(self) -> tuple[int, int]:
        return tuple(self.rig.cameras[self.camera].model.image_size)

    def angles(self) -> tuple[float, float]:
        return tuple(self.turntable.position(self.axes[name]) if name in self.axes else 0.0
                     for name in ("pan", "tilt"))

    def shift_mm(self) -> np.ndarray:
        """Where the stage has moved the camera, in its own frame (mm)."""
        if self.stage is None:
            return np.zeros(3)
        return np.array([self.stage.position(self.stage_axes[c]) if c in self.stage_axes
                         else 0.0 for c in "xyz"])

    def grab(self) -> Grab:
        from core.kinematics import Pose
        from core.twin.render import Renderer

        pan, tilt = self.angles()
        board = self.rig.board_in_world(self.target, pan, tilt)
        seat = self.rig.camera_in_world(self.camera, pan, tilt)
        seat = Pose(seat.R, seat.t + seat.R @ self.shift_mm())  # x_world = R (x + d) + t
        pose = board.then(seat.inverse())
        if self._renderer is None:
            self._renderer = Renderer(self.rig.cameras[self.camera].model, supersample=2)
        image = self._renderer.render(self.rig.targets[self.target].target, pose.R, pose.t,
                                      blur_sigma_px=self.blur_sigma_px,
                                      noise_std=self.noise_std, rng=self._rng,
                                      exposure=self.exposure)
        return Grab(image, time.time())

    def set_exposure_ms(self, value: float) -> None:
        self.exposure = value / 10.0  # 10 ms: the renderer's nominal light

    def set_gain(self, value: float) -> None:
        raise DeviceError(self.name, "the twin's cameras have no gain")

    def close(self) -> None:
        """Nothing to release."""


def open_camera(name: str, spec: dict, turntable, axes: dict[str, str], stage=None,
                stage_axes: dict[str, str] | None = None):
    """A camera from a sequence file's entry: backend opencv (source), replay
    (imageset, camera) or twin (target, camera: the rig's camera, default `name`; riding
    `stage` when given)."""
    backend = spec.get("backend")
    if backend == "opencv":
        return OpenCvCamera(str(spec.get("source", "0")))
    if backend == "replay":
        return ReplayCamera(spec["imageset"], spec.get("camera", name))
    if backend == "twin":
        return TwinLiveCamera(spec.get("camera", name), spec["target"], turntable, axes,
                              stage=stage, stage_axes=stage_axes)
    raise InputError(f"camera {name}: backend {backend!r} is not one of opencv, replay, twin")


class TwinHandheldCamera:
    """One of the twin's cameras watching a simulated operator hold `target` up to it:
    the board rests at one of `board_views`' calibration poses for `hold_frames` grabs,
    then glides to the next over `move_frames` grabs (rotation slerped, translation
    straight), and so on around `poses` poses; as a person does for the intrinsics
    wizard's live capture. Deterministic: every grab is the next step."""

    def __init__(self, camera: str, target: str, rig=None, poses: int = 20,
                 hold_frames: int = 12, move_frames: int = 8, noise_std: float = 1.5,
                 blur_sigma_px: float = 0.6, seed: int = 0):
        from core.twin.rig import default_rig

        self.rig = rig or default_rig()
        if camera not in self.rig.cameras:
            raise InputError(f"the rig has no camera {camera!r}")
        self.name = f"twin camera {camera} (board held by hand)"
        self.model = self.rig.cameras[camera].model
        self.target = self.rig.targets[target].target
        self._rng = np.random.default_rng(seed)
        self._poses = poses
        self._views = self._renderer = None  # prepared at the first grab (a second)
        self.hold_frames, self.move_frames = hold_frames, move_frames
        self.noise_std, self.blur_sigma_px = noise_std, blur_sigma_px
        self._step = 0

    def image_size(self) -> tuple[int, int]:
        return tuple(self.model.image_size)

    def board_pose(self, step: int) -> tuple[np.ndarray, np.ndarray]:
        """R_cam_board, t_cam_board_mm at grab number `step`."""
        from scipy.spatial.transform import Rotation, Slerp

        from core.twin.poses import board_views

        if self._views is None:
            self._views = board_views(self.model, self.target, self._poses, self._rng)

        period = self.hold_frames + self.move_frames
        index, phase = divmod(step, period)
        (R0, t0) = self._views[index % len(self._views)]
        if phase < self.hold_frames:
            return R0, t0
        R1, t1 = self._views[(index + 1) % len(self._views)]
        s = (phase - self.hold_frames + 1) / (self.move_frames + 1)
        R = Slerp([0.0, 1.0], Rotation.from_matrix([R0, R1]))(s).as_matrix()
        return R, (1 - s) * t0 + s * t1

    def grab(self) -> Grab:
        from core.twin.render import Renderer

        R, t = self.board_pose(self._step)
        self._step += 1
        if self._renderer is None:
            self._renderer = Renderer(self.model, supersample=1)
        image = self._renderer.render(self.target, R, t, blur_sigma_px=self.blur_sigma_px,
                                      noise_std=self.noise_std, rng=self._rng)
        return Grab(image, time.time())

    def set_exposure_ms(self, value: float) -> None:
        raise DeviceError(self.name, "the simulated hand-held view has no exposure to set")

    def set_gain(self, value: float) -> None:
        raise DeviceError(self.name, "the twin's cameras have no gain")

    def close(self) -> None:
        """Nothing to release."""
