"""The drivers rotvis has, by the names the command line and the rig configuration use,
and their emulators for `rotvis device emulate`."""

from __future__ import annotations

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


def open_camera(name: str, spec: dict, turntable, axes: dict[str, str], stage=None,
                stage_axes: dict[str, str] | None = None):
    """A camera from a sequence file's entry: backend opencv (source), replay
    (imageset, camera) or twin (target, camera: the rig's camera, default `name`; riding
    `stage` when given)."""
    backend = spec.get("backend")
    if backend == "opencv":
        from devices.cameras.opencv import OpenCvCamera

        return OpenCvCamera(str(spec.get("source", "0")))
    if backend == "replay":
        from devices.cameras.replay import ReplayCamera

        return ReplayCamera(spec["imageset"], spec.get("camera", name))
    if backend == "twin":
        from devices.cameras.twin import TwinLiveCamera

        return TwinLiveCamera(spec.get("camera", name), spec["target"], turntable, axes,
                              stage=stage, stage_axes=stage_axes)
    if backend == "genicam":
        from core.acquisition.hardware import genicam_options
        from devices.cameras.genicam import GenicamCamera

        return GenicamCamera(**genicam_options(spec, f"camera {name}"))
    raise InputError(say("camera {camera}: backend {backend!r} is not one of opencv, replay, "
                         "twin", camera=name, backend=backend))
