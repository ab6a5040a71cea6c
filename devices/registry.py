"""The drivers rotvis has, by the names the command line and the rig configuration use,
and their emulators for `rotvis device emulate`."""

from __future__ import annotations

from core.errors import InputError


def _pi_gcs(port: str, **options):
    from devices.pi_gcs import PiGcsController

    return PiGcsController(port, **options)


def _grbl(port: str, **options):
    from devices.grbl import GrblController

    return GrblController(port, **options)


def _grbl_emulator():
    from devices.grbl_emulator import GrblEmulator

    return GrblEmulator()


def _sim(port: str, **options):
    from devices.sim_motion import sim_turntable

    return sim_turntable(port or "twin")


def _sim_stage(port: str, **options):
    from devices.sim_motion import sim_stage

    return sim_stage(port or "twin")


def _pi_gcs_emulator():
    from devices.pi_gcs_emulator import PiGcsEmulator

    return PiGcsEmulator()


DRIVERS = {"pi-gcs": (_pi_gcs, "Physik Instrumente GCS 2 controllers (C-863, C-884, ...)"),
           "grbl": (_grbl, "GRBL 1.1 G-code controllers (home-built and open turntables)"),
           "sim": (_sim, "the digital twin's turntable, in this process (simulated)"),
           "sim-stage": (_sim_stage, "the digital twin's translation stage under the main "
                         "camera, in this process (simulated)")}
EMULATORS = {"pi-gcs": _pi_gcs_emulator, "grbl": _grbl_emulator}


def open_controller(driver: str, port: str, **options):
    """A connected `core.motion.MotionController`; InputError for an unknown driver."""
    if driver not in DRIVERS:
        raise InputError(f"unknown driver {driver!r} (this version has: "
                         f"{', '.join(DRIVERS)})", "--driver")
    return DRIVERS[driver][0](port, **options)


def new_emulator(driver: str):
    if driver not in EMULATORS:
        raise InputError(f"no emulator for {driver!r} (this version emulates: "
                         f"{', '.join(EMULATORS)})")
    return EMULATORS[driver]()
