"""The drivers rotvis has, by the names the command line and the rig configuration use,
and their emulators for `rotvis device emulate`."""

from __future__ import annotations

from collections.abc import Callable

from core.acquisition.hardware import camera_simulated
from core.errors import InputError
from core.messages import say


def _pi_gcs(port: str, *, baudrate: int = 115200, timeout_s: float = 1.0,
            unit: str = "deg"):
    """A PI controller on the serial port `port`: `baudrate` in bit/s, `timeout_s` the
    seconds each read and write may take, `unit` the stages' ("deg" or "mm")."""
    from devices.controllers.pi_gcs import PiGcsController
    from devices.transport.serial_line import SerialLine

    line = SerialLine(port, f"pi-gcs at {port}", baudrate=baudrate, timeout_s=timeout_s)
    return PiGcsController(line, unit=unit)


def _grbl(port: str, *, baudrate: int = 115200, timeout_s: float = 1.0, unit: str = "deg"):
    """A GRBL or grblHAL controller on the serial port `port`, with the axes its status
    report has (X, Y, Z, and A, B, C on a larger board): `baudrate` in bit/s, `timeout_s`
    the seconds each read and write may take, `unit` the axes' as it is set up ("deg")."""
    from devices.controllers.grbl import GrblController
    from devices.transport.serial_line import SerialLine

    line = SerialLine(port, f"grbl at {port}", baudrate=baudrate, timeout_s=timeout_s)
    return GrblController(line, unit=unit)


def _grbl_emulator(axes: int | None):
    """A GRBL board of `axes` axes (3 to 6; 3 when None)."""
    from devices.emulators.grbl import GrblEmulator

    return GrblEmulator(axes=3 if axes is None else axes)


def _sim(port: str, **options):
    from devices.controllers.sim import sim_turntable

    return sim_turntable(port or "twin")


def _sim_stage(port: str, **options):
    from devices.controllers.sim import sim_stage

    return sim_stage(port or "twin")


def _pi_gcs_emulator(axes: int | None):
    """A PI controller, with the axes of its own (`axes` must be None)."""
    from devices.emulators.pi_gcs import PiGcsEmulator

    if axes is not None:
        raise InputError(say("the pi-gcs emulator has axes of its own; only grbl's takes a "
                             "number of them"), "--axes")
    return PiGcsEmulator()


DRIVERS = {"pi-gcs": (_pi_gcs, "Physik Instrumente GCS 2 controllers (C-863, C-884, ...)"),
           "grbl": (_grbl, "GRBL 1.1 and grblHAL G-code controllers, axes X, Y, Z and A, B, C "
                    "(home-built and open turntables)"),
           "sim": (_sim, "the digital twin's turntable, in this process (simulated)"),
           "sim-stage": (_sim_stage, "the digital twin's translation stage under the main "
                         "camera, in this process (simulated)")}
EMULATORS = {"pi-gcs": _pi_gcs_emulator, "grbl": _grbl_emulator}


def open_controller(driver: str, port: str, **options):
    """A connected `core.acquisition.motion.MotionController`; InputError for an unknown driver."""
    if driver not in DRIVERS:
        raise InputError(say("unknown driver {driver!r} (this version has: {drivers})",
                             driver=driver, drivers=", ".join(DRIVERS)), "--driver")
    return DRIVERS[driver][0](port, **options)


def new_emulator(driver: str, axes: int | None = None):
    """An emulated controller for `rotvis device emulate`: `axes` the number of a GRBL
    board's (3 to 6, default 3); InputError for an unknown driver, or axes for another."""
    if driver not in EMULATORS:
        raise InputError(say("no emulator for {driver!r} (this version emulates: {drivers})",
                             driver=driver, drivers=", ".join(EMULATORS)))
    return EMULATORS[driver](axes)


def open_camera(name: str, spec: dict):
    """A capture device from a sequence file's or the hardware configuration's entry:
    backend opencv (source), replay (imageset, camera), pylon (`core.acquisition.hardware`'s
    keys) or genicam (`core.acquisition.hardware.genicam_options`). The twin's cameras,
    which render one target each, come from `SequenceCameras`."""
    backend = spec.get("backend")
    if backend == "pylon":
        return pylon_camera(spec)
    if backend == "opencv":
        from devices.cameras.opencv import OpenCvCamera

        return OpenCvCamera(str(spec.get("source", "0")))
    if backend == "replay":
        from devices.cameras.replay import ReplayCamera

        return ReplayCamera(spec["imageset"], spec.get("camera", name))
    if backend == "genicam":
        from core.acquisition.hardware import genicam_options
        from devices.cameras.genicam import GenicamCamera

        return GenicamCamera(**genicam_options(spec, f"camera {name}"))
    raise InputError(say("camera {camera}: backend {backend!r} is not one of opencv, replay, "
                         "pylon, genicam", camera=name, backend=backend))


def pylon_camera(spec: dict, image_size: tuple[int, int] | None = None):
    """The Basler camera of a configuration entry (`core.acquisition.hardware`'s keys),
    open; with `image_size` (width, height px) and no roi, it takes images of that size."""
    from devices.cameras.pylon import PylonCamera

    roi = spec.get("roi") or (None if image_size is None else (0, 0, *image_size))
    return PylonCamera(serial=spec.get("serial"), user_name=spec.get("user_name"),
                       ip=spec.get("ip"), network=spec.get("network", False),
                       pixel_format=spec.get("pixel_format"),
                       exposure_us=spec.get("exposure_us"), gain_db=spec.get("gain_db"),
                       roi=roi, trigger=spec.get("trigger", "software"),
                       timeout_s=spec.get("timeout_s", 2.0))


class SequenceCameras:
    """The cameras of a sequence or of the rig (`specs`: name to entry) as
    `core.acquisition.sequences.acquire_per_target` and the wizards ask for them, by
    camera and target: each capture device (opencv, replay, pylon, genicam) opened once;
    a twin's camera, and the twin's feed of pylon's emulator (``twin_feed``: a
    `devices.cameras.emulated_pylon.TwinFedPylonCamera` over the one pylon device), once
    for each target it renders (the entry's ``target``, or the one asked for). The twin
    renders `rig` (its default when None); the camera called `stage_camera` rides
    `stage` (a motion controller whose axes `stage_axes` maps from the camera's x, y, z).
    Asked for a board held by hand, a twin's camera (or the twin's feed) shows the twin's
    simulated operator holding it instead, starting again at every ask; a real camera is
    itself. `close()` closes them all."""

    def __init__(self, specs: dict[str, dict], turntable, axes: dict[str, str], stage=None,
                 stage_axes: dict[str, str] | None = None, rig=None,
                 stage_camera: str = "main"):
        self.specs, self.turntable, self.axes = specs, turntable, axes
        self.stage, self.stage_axes, self.rig = stage, stage_axes or {}, rig
        self.stage_camera = stage_camera
        self._devices: dict[str, object] = {}
        self._feeds: dict[tuple[str, str], object] = {}
        self._handheld: list = []  # the held-by-hand views handed out, closed with the rest
        self.places: dict[str, int] = {}  # the twin's static targets moved: register places

    def __call__(self, name: str, target: str, held_by_hand: bool = False):
        spec = self.specs.get(name)
        if spec is None:
            raise InputError(say("the hardware configuration has no camera {name!r} (it has "
                                 "{cameras})", name=name, cameras=", ".join(self.specs)))
        target = spec.get("target", target)
        if camera_simulated(spec):
            if held_by_hand:
                self._handheld.append(self._twin(name, spec, target, held_by_hand=True))
                return self._handheld[-1]
            if (name, target) not in self._feeds:
                self._feeds[(name, target)] = self._twin(name, spec, target)
            return self._feeds[(name, target)]
        if name not in self._devices:
            self._devices[name] = open_camera(name, spec)
        return self._devices[name]

    def places_itself(self, cameras) -> bool:
        """Whether every one of `cameras` shows the twin, whose static boards `place`
        moves (no one need move them by hand)."""
        return all(camera_simulated(self.specs[name]) for name in cameras)

    def placer(self, ask: Callable):
        """The `core.acquisition.sequences.acquire` `place_target` of these cameras: a
        shot whose cameras all show the twin has the twin's target moved to its place
        for their next images; any other shot is `ask(shot)`'s (the operator's, who
        moves the board and answers)."""
        def place(shot) -> None:
            if self.places_itself(shot.cameras):
                self.places[shot.target] = shot.place
            else:
                ask(shot)
        return place

    def _twin(self, name: str, spec: dict, target: str, held_by_hand: bool = False):
        from devices.cameras.emulated_pylon import TwinFedPylonCamera
        from devices.cameras.twin import TwinHandheldCamera, TwinLiveCamera

        camera = spec.get("camera", name)
        if held_by_hand:
            twin = TwinHandheldCamera(camera, target, self.rig)
        else:
            on_stage = self.stage is not None and name == self.stage_camera
            twin = TwinLiveCamera(camera, target, self.turntable, self.axes, rig=self.rig,
                                  stage=self.stage if on_stage else None,
                                  stage_axes=self.stage_axes if on_stage else None,
                                  places=self.places)
        if spec.get("backend") == "twin":
            return twin
        if name not in self._devices:
            self._devices[name] = pylon_camera(spec, twin.image_size())
        return TwinFedPylonCamera(self._devices[name], twin)

    def warnings(self) -> list[str]:
        """What the opened cameras could not do as their entries ask (a feature a GenICam
        device lacks), one sentence each."""
        return [w for camera in self._devices.values() for w in getattr(camera, "warnings", [])]

    def close(self) -> None:
        for camera in [*self._handheld, *self._feeds.values(), *self._devices.values()]:
            camera.close()
        self._handheld.clear()
        self._feeds.clear()
        self._devices.clear()
