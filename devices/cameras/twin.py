"""The digital twin's cameras (`core.acquisition.capture.Camera`): rendering their target
live at the turntable's current angles, or a board a simulated operator holds up.
Only by explicit choice; everything taken with them is marked simulated."""

from __future__ import annotations

import time

import numpy as np

from core.acquisition.capture import Grab
from core.errors import DeviceError, InputError


def stage_shift_mm(stage, stage_axes: dict[str, str]) -> np.ndarray:
    """Where a stage (a `core.acquisition.motion.MotionController`, or None) has moved the
    camera on it, along the camera's own x, y, z (`stage_axes` maps them to the stage's
    axes; one it lacks stays at 0), mm."""
    if stage is None:
        return np.zeros(3)
    return np.array([stage.position(stage_axes[c]) if c in stage_axes else 0.0
                     for c in "xyz"])


def placed(rig, places: dict[str, int]):
    """The twin's `rig` with each static target of `places` at its register place."""
    for target, place in places.items():
        rig = rig.with_target_at(target, rig.register_place(target, place))
    return rig


class TwinLiveCamera:
    """One of the twin's cameras, rendering `target` as it stands at the turntable's
    current angles (read from `turntable`, any motion controller, and its `axes`
    mapping of pan and tilt to the controller's axis names). With a `stage` (a motion
    controller whose axes `stage_axes` maps from the camera's own "x", "y", "z", mm)
    the camera sits moved by the stage's positions along its own axes. `places` (target
    name to register place, `core.twin.rig.Rig.register_place`; shared with the other
    twin cameras, changed between grabs) says where a static target has been moved."""

    def __init__(self, camera: str, target: str, turntable, axes: dict[str, str],
                 rig=None, noise_std: float = 1.5, blur_sigma_px: float = 0.6, seed: int = 0,
                 stage=None, stage_axes: dict[str, str] | None = None,
                 places: dict[str, int] | None = None):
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
        self.places = {} if places is None else places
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
        return stage_shift_mm(self.stage, self.stage_axes)

    def grab(self) -> Grab:
        from core.geometry.kinematics import Pose
        from core.twin.render import Renderer

        pan, tilt = self.angles()
        rig = placed(self.rig, self.places)
        board = rig.board_in_world(self.target, pan, tilt)
        seat = rig.camera_in_world(self.camera, pan, tilt)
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
        """R_board_in_camera, t_board_in_camera_mm at grab number `step`."""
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
