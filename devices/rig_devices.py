"""The rig's devices opened from a `core.acquisition.hardware.HardwareConfig`: the turntable, the
stage (if any) and the cameras, built once by the application and handed to every
wizard (no globals), closed together.

Cameras are opened when first asked for, by `devices.registry.SequenceCameras` (the
one way to open a sequence's or the rig's cameras): a capture device (opencv, pylon,
genicam) can be open only once, so the same object is handed out to every wizard
again. A ``twin`` camera, and a pylon camera with ``twin_feed`` (pylon's emulator shown
the twin's renders through the one pylon device), render the digital twin at the
turntable's read-back angles, riding the stage if it is the main camera; asked for a
board "held by hand" (the intrinsics wizard), they show the twin's simulated operator
holding it instead.
"""

from __future__ import annotations

import contextlib
import logging
import threading
from pathlib import Path

from core.acquisition.hardware import ControllerEntry, HardwareConfig, camera_simulated
from core.acquisition.motion import halted
from core.errors import DeviceError, InputError, RotvisError
from core.files import check_schema, dump_yaml, read_yaml, write_atomically
from core.messages import say
from core.numbers import checked_number
from devices.cameras.twin import placed, stage_shift_mm
from devices.registry import SequenceCameras, open_controller

LOG = logging.getLogger("rotvis.devices")
SETTLE_S = 0.2  # a real turntable, after on-target and before the image (s)
STATE_FILE = "simulated-rig.yaml"  # in a project folder: where the twin's axes were left
STATE_SCHEMA = 1


class RigDevices:
    def __init__(self, config: HardwareConfig, turntable, stage, rig):
        self.config, self.turntable, self.stage, self.rig = config, turntable, stage, rig
        self.cameras = SequenceCameras(  # opened when asked for, until close()
            config.cameras, turntable, dict(config.turntable.axes), stage=stage,
            stage_axes={} if config.stage is None else dict(config.stage.axes), rig=rig)
        self.motion_stopped = False  # since the operator's stop, until motion is allowed
        self._motion_listeners: list = []
        self._state_file: Path | None = None  # where the simulated axes are kept
        self._state_lock = threading.Lock()
        for controller in self._simulated_controllers().values():
            controller.on_moved(self._keep_state)

    @property
    def simulated(self) -> bool:
        return self.config.simulated

    @property
    def pan_axis(self) -> str:
        """The controller's name of the pan axis."""
        return self.config.turntable.axes["pan"]

    @property
    def turntable_axes(self) -> dict[str, str]:
        return dict(self.config.turntable.axes)

    @property
    def stage_axes(self) -> dict[str, str]:
        return {} if self.config.stage is None else dict(self.config.stage.axes)

    @property
    def settle_s(self) -> float:
        """How long the turntable is left to settle before an image (none for the twin's)."""
        return 0.0 if self.config.turntable.driver == "sim" else SETTLE_S

    def takes_simulated(self, *cameras: str) -> bool:
        """Whether images that `cameras` take on this rig are simulated (the same rule as
        the command line's: a twin's camera, or the twin's turntable)."""
        return self.config.takes_simulated(cameras)

    def is_twin(self, camera: str) -> bool:
        """Whether the camera shows the digital twin (its own camera, or pylon's emulator
        fed by it): its images are simulated, of the twin's targets and camera model."""
        return camera_simulated(self.config.cameras.get(camera, {}))

    def sequence_turntable(self) -> dict:
        """The turntable entry of a `core.acquisition.sequences.Sequence` (driver, port, the
        controller's names of pan and tilt)."""
        return self.config.turntable.to_spec()

    def camera(self, name: str, target: str, held_by_hand: bool = False):
        """The `core.acquisition.capture.Camera` called `name`, watching `target` (for the
        twin: the rig's target of that name; `held_by_hand`: the twin's operator holding
        it up); the same device for every wizard, open until `close()`."""
        return self.cameras(name, target, held_by_hand)

    def rig_as_it_stands(self, places: dict[str, int] | None = None):
        """The twin's rig with the main camera where the stage has put it (and the static
        targets of `places` at those register places), as the twin's cameras render it:
        what a scenario of the simulated rig is to show."""
        rig = placed(self.rig, places or {})
        if self.stage is None:
            return rig
        return rig.with_main_camera_moved(stage_shift_mm(self.stage, self.stage_axes))

    def sees(self, camera: str, target: str, pan_deg: float, tilt_deg: float,
             place: int | None = None) -> bool:
        """Whether `camera`'s image at these turntable readings (deg), with a static
        `target` at its register `place` (None: where it stands), will show the whole
        `target`: for a camera showing the twin, predicted on the rig as it stands
        (`rig_as_it_stands`, `core.twin.rig.Rig.detects`: no render); True for any other,
        whose view nothing tells before its image."""
        if not self.is_twin(camera):
            return True
        spec = self.config.cameras[camera]  # the twin's camera and target it shows
        target = spec.get("target", target)
        rig = self.rig_as_it_stands({} if place is None else {target: place})
        return rig.detects(spec.get("camera", camera), target, pan_deg, tilt_deg)

    def _simulated_controllers(self) -> dict:
        """The twin's controllers among the rig's, by role ("turntable", "stage")."""
        return {role: controller for role, controller in (("turntable", self.turntable),
                                                          ("stage", self.stage))
                if getattr(controller, "simulated", False)}

    def keep_state_in(self, folder: Path) -> RotvisError | None:
        """Keep the twin's axes (its turntable's and its stage's) with the project in
        `folder`: stand them where its STATE_FILE says they were left, and write that
        file, whole, after every move from now on; a project without the file starts at
        every axis's 0. Returns None, or why the file could not be restored (the axes
        then stay where they are). The twin's stage carries the main camera:
        forgotten on restart, the camera was back off the axis while the registration
        and the axes taken where the alignment had put it stayed valid."""
        controllers = self._simulated_controllers()
        if not controllers or self._state_file == folder / STATE_FILE:
            return None
        path = folder / STATE_FILE
        with self._state_lock:
            self._state_file = None  # nothing is written while the axes are placed
            try:
                positions = _read_state(path, controllers) if path.exists() else {
                    role: dict.fromkeys(c.axes(), 0.0) for role, c in controllers.items()}
                for role, axes in positions.items():
                    for axis, value in axes.items():
                        controllers[role].place(axis, value)
                problem = None
            except RotvisError as exc:
                problem = exc
            self._state_file = path
        return problem

    def _keep_state(self) -> None:
        """Write where the twin's axes stand into the project's STATE_FILE (after a move)."""
        with self._state_lock:
            if self._state_file is None:
                return
            document = {"rotvis_simulated_rig": STATE_SCHEMA, **{
                role: {axis: round(float(c.position(axis)), 6) for axis in c.axes()}
                for role, c in self._simulated_controllers().items()}}
            try:
                write_atomically(self._state_file, dump_yaml(document))
            except (OSError, InputError) as exc:  # the move stands: its record is missing
                LOG.warning("%s not written (%s): the simulated axes' place is not kept",
                            self._state_file, exc)

    @property
    def controllers(self) -> list:
        """The rig's motion controllers: the turntable's, and the stage's if it has one."""
        return [c for c in (self.turntable, self.stage) if c is not None]

    def stop_all(self) -> list[str]:
        """Halt every axis of every controller now, from any thread (a move under way in
        another thread raises `core.errors.Stopped`, and so does every later one until
        `allow_motion`); the controllers that could not be told, as sentences."""
        failed = []
        for controller in self.controllers:
            try:
                controller.stop()
            except DeviceError as exc:
                failed.append(str(exc))
        self._motion_changed(True)
        return failed

    def stop_before_closing(self, jobs_running: bool) -> list[str]:
        """The application is closing: nothing may go on moving the rig once its window is
        gone. Every controller with axes in motion is stopped, and every other one too
        while `jobs_running` (a job between two moves would start the next), from this
        thread while a job waits for its move in another (the job then ends, Stopped);
        a sentence for each that was moving: which axes stood where, or why they could
        not be stopped."""
        sentences = []
        for controller in self.controllers:
            if controller.in_motion():
                sentences.append(halted(controller, controller.stop))
            elif jobs_running:
                with contextlib.suppress(DeviceError):  # moving nothing; its job will say
                    controller.stop()
        return sentences

    def allow_motion(self) -> None:
        """The operator starts motion again after `stop_all`."""
        for controller in self.controllers:
            controller.allow_motion()
        self._motion_changed(False)

    def on_motion_changed(self, listener) -> None:
        """Call `listener(stopped)` (from whichever thread stopped or allowed motion)
        whenever the rig is stopped or allowed to move again."""
        self._motion_listeners.append(listener)

    def _motion_changed(self, stopped: bool) -> None:
        changed = stopped != self.motion_stopped
        self.motion_stopped = stopped
        if changed:
            for listener in self._motion_listeners:
                listener(stopped)

    def close(self) -> None:
        self.cameras.close()
        for device in (self.turntable, self.stage):
            if device is not None:
                device.close()


def connect(config: HardwareConfig, rig=None) -> RigDevices:
    """Open the configuration's controllers, each with the axes it is to move (a
    DeviceError or InputError names the one that failed; those opened before it are
    closed again). `rig`: the digital twin the ``twin`` cameras render (its default
    when None)."""
    from core.twin.rig import default_rig

    turntable = _opened(config.turntable, of_stage=False)
    try:
        stage = (None if config.stage is None
                 else _opened(config.stage, of_stage=True))
    except Exception:
        turntable.close()
        raise
    return RigDevices(config, turntable, stage, rig or default_rig())


def _read_state(path: Path, controllers: dict) -> dict[str, dict[str, float]]:
    """The axes' positions in a STATE_FILE, by role and axis, each a number within its
    axis's travel; SchemaError or InputError naming the file otherwise."""
    document = check_schema(read_yaml(path), "rotvis_simulated_rig", STATE_SCHEMA, path,
                            say("simulated rig's state"))
    positions = {}
    for role, controller in controllers.items():
        axes = document.get(role, {})
        if not isinstance(axes, dict) or not set(axes) <= set(controller.axes()):
            raise InputError(say("{role}: must map axes of the {name} to where they stand",
                                 role=role, name=controller.name), str(path))
        positions[role] = {str(axis): checked_number(value, f"{path}: {role}.{axis}",
                                                     *_travel(controller, axis))
                           for axis, value in axes.items()}
    return positions


def _travel(controller, axis: str) -> tuple[float, float]:
    limits = controller.limits(axis)
    return limits.low, limits.high


def _opened(entry: ControllerEntry, of_stage: bool):
    """The entry's controller (the turntable's, or the stage's when `of_stage`),
    connected; InputError, and the controller closed again, when an axis the entry names
    is none of those the controller reports."""
    controller = open_controller(entry.driver, entry.port)
    reported = controller.axes()
    for role, axis in entry.axes.items():
        if axis not in reported:
            controller.close()
            sentence = (say("the stage's {role} axis {axis!r} is none of its axes (it "
                            "reports {axes})", role=role, axis=axis, axes=", ".join(reported))
                        if of_stage else
                        say("the {role} axis {axis!r} is none of its axes (it reports "
                            "{axes})", role=role, axis=axis, axes=", ".join(reported)))
            raise InputError(sentence, controller.name)
    return controller
