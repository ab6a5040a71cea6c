"""`rotvis device ...`: the motion controllers from the command line (FORMATS section 1).

list (ports and drivers), position, move, home, stop, and emulate (serve an emulated
controller on a pseudo-terminal until stopped); cameras (the pylon and genicam cameras
this computer sees). Each command returns the result dict that `app.cli.main.main` prints.
"""

from __future__ import annotations

import argparse
import sys

from app.cli.arguments import number

MOST_TIMEOUT_S = 86400.0  # a day: no move or homing takes longer


def add_device_commands(commands) -> None:
    device = commands.add_parser("device", help="motion controllers: list, position, move, "
                                 "home, stop, emulate; and the cameras this computer sees")
    actions = device.add_subparsers(dest="action", metavar="ACTION", required=True,
                                    parser_class=type(device))
    p = actions.add_parser("list", help="the serial ports this machine has, and the drivers")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_list)
    for name, help_text, run in (
            ("position", "the controller's axis positions (deg, or mm for a linear stage)",
             _position),
            ("move", "move one axis and wait until it is on target", _move),
            ("home", "find an axis's reference (all axes without --axis)", _home),
            ("stop", "stop every axis now", _stop)):
        p = actions.add_parser(name, help=help_text)
        p.add_argument("--driver", required=True, help="pi-gcs or grbl (see rotvis device list)")
        p.add_argument("--port", required=True, help="serial port, e.g. /dev/ttyUSB0 or the "
                       "path rotvis device emulate printed")
        p.add_argument("--timeout", type=number(above=0, high=MOST_TIMEOUT_S), default=60.0,
                       help="seconds to wait for a "
                       "move (default 60)")
        if name in ("move", "home"):
            p.add_argument("--axis", required=name == "move", help="the controller's axis "
                           "(pi-gcs: 1, 2, ...; grbl: X, Y, Z, and A, B, C on a board that "
                           "has them)")
        if name == "move":
            p.add_argument("--to", type=number(), required=True, help="the target (deg or mm)")
        p.add_argument("--json", action="store_true", help="print the result as JSON")
        p.set_defaults(run=run)
    p = actions.add_parser("emulate", help="serve an emulated controller on a pseudo-terminal "
                           "(prints its port) until stopped")
    p.add_argument("driver", help="pi-gcs or grbl")
    p.add_argument("--axes", type=number(3, 6, whole=True), help="grbl only: the board's "
                   "number of axes, X, Y, Z then A, B, C (default 3; 4 to 6 as grblHAL's)")
    p.set_defaults(run=_emulate)
    p = actions.add_parser("cameras", help="the pylon and genicam cameras this computer sees "
                           "(USB and emulated; GigE only with --network)")
    p.add_argument("--network", action="store_true", help="also look for GigE cameras (a "
                   "broadcast out of every network card)")
    p.add_argument("--producer", help="genicam: the GenTL producer (.cti) to ask (default: "
                   "those in the folders of GENICAM_GENTL64_PATH)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_cameras)


def _list(args: argparse.Namespace, progress) -> dict:
    from serial.tools import list_ports

    from devices.registry import DRIVERS

    ports = [{"port": p.device, "description": p.description} for p in list_ports.comports()]
    summary = ["serial ports:"] + ([f"  {p['port']}: {p['description']}" for p in ports]
                                   or ["  none"])
    summary += ["drivers:"] + [f"  {name}: {text}" for name, (_, text) in DRIVERS.items()]
    return {"ports": ports, "drivers": list(DRIVERS), "summary": summary}


def _cameras(args: argparse.Namespace, progress) -> dict:
    """Every backend's cameras; a backend that cannot look (its extra missing, no GenTL
    producer) is a line saying why, not a failure."""
    from core.errors import DeviceError, InputError
    from devices.cameras.genicam import find_genicam_cameras
    from devices.cameras.pylon import find_pylon_cameras

    cameras, unavailable, summary = [], {}, []
    for backend, find in (("pylon", lambda: find_pylon_cameras(network=args.network)),
                          ("genicam", lambda: find_genicam_cameras(args.producer))):
        try:
            found = find()
        except (InputError, DeviceError) as exc:
            why = getattr(exc, "sentence", str(exc))  # a DeviceError's is without its device
            unavailable[backend] = why
            summary.append(f"{backend}: not looked for: {why}")
            continue
        cameras += found
        summary.append(f"{backend}: {len(found)} camera{'s' * (len(found) != 1)}")
        summary += [f"  {c['serial']}: {c['label']}" for c in found]
    if not args.network:
        summary.append("(GigE cameras not looked for: --network broadcasts for them)")
    return {"cameras": cameras, "unavailable": unavailable, "summary": summary}


def _connected(args):
    from devices.registry import open_controller

    return open_controller(args.driver, args.port)


def _position(args, progress) -> dict:
    controller = _connected(args)
    try:
        positions = {axis: controller.position(axis) for axis in controller.axes()}
        unit = controller.limits(controller.axes()[0]).unit
    finally:
        controller.close()
    return {**positions, "summary": [f"{axis}: {value:g} {unit}"
                                     for axis, value in positions.items()]}


def _move(args, progress) -> dict:
    controller = _connected(args)
    try:
        reached = controller.move_to(args.axis, args.to, timeout_s=args.timeout)
        unit = controller.limits(args.axis).unit
    finally:
        controller.close()
    return {"axis": args.axis, "position": reached,
            "summary": [f"axis {args.axis} on target at {reached:g} {unit}"]}


def _home(args, progress) -> dict:
    controller = _connected(args)
    try:
        axes = [args.axis] if args.axis else controller.axes()
        for axis in axes:
            controller.home(axis, timeout_s=args.timeout)
        positions = {axis: controller.position(axis) for axis in axes}
    finally:
        controller.close()
    return {"homed": positions, "summary": [f"axis {axis} referenced, at {value:g}"
                                            for axis, value in positions.items()]}


def _stop(args, progress) -> dict:
    controller = _connected(args)
    try:
        controller.stop()
        positions = {axis: controller.position(axis) for axis in controller.axes()}
    finally:
        controller.close()
    return {"stopped": positions, "summary": [f"stopped; {axis} at {value:g}"
                                              for axis, value in positions.items()]}


def _emulate(args, progress) -> dict:
    import contextlib
    import signal
    import sys
    import threading

    from devices.emulators.pty_server import PtyServer
    from devices.registry import new_emulator

    emulator = new_emulator(args.driver, args.axes)
    done = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    with PtyServer(emulator) as server:
        print(server.port, flush=True)
        print(f"rotvis: emulating a {args.driver} controller on {server.port}; "
              "Ctrl-C or SIGTERM stops it", file=sys.stderr, flush=True)
        with contextlib.suppress(KeyboardInterrupt):  # Ctrl-C: the normal end
            done.wait()
    return {"summary": []}


def add_acquire_command(commands) -> None:
    p = commands.add_parser("acquire", help="run an acquisition sequence into an image set "
                            "(valid after every frame; a rerun resumes it)")
    p.add_argument("sequence", help="the sequence file (YAML)")
    p.add_argument("-o", "--output", required=True, help="the image set's folder")
    p.add_argument("--port", help="the turntable's port (wins over the sequence file's)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")
    p.set_defaults(run=_acquire, interrupted="the image set keeps every shot taken; the "
                   "same command resumes it")


def _acquire(args, progress) -> dict:
    from core.acquisition.hardware import images_simulated
    from core.acquisition.sequences import acquire_per_target, load_sequence, place_request
    from core.errors import InputError
    from core.files import check_folder_writable
    from core.formats.imageset import load_imageset
    from core.jobs import run_job
    from core.messages import say
    from devices.registry import SequenceCameras, open_controller

    sequence = load_sequence(args.sequence)
    check_folder_writable(args.output)
    table = sequence.turntable
    turntable = open_controller(table["driver"], args.port or table.get("port", ""))
    cameras = SequenceCameras(sequence.cameras, turntable, table["axes"])

    def ask(shot) -> None:  # the operator at the terminal moves the board, then answers
        progress.end_line()  # the bar's line ends before the question
        print(f"{place_request(shot, sequence)}; then press Enter.", file=sys.stderr)
        try:
            input()
        except EOFError:
            raise InputError(say("no answer to the move of the board {target!r} to its place "
                                 "{place} (standard input closed): run rotvis acquire at a "
                                 "terminal", target=shot.target, place=shot.place),
                             args.sequence) from None

    try:
        simulated = images_simulated(table["driver"], sequence.cameras.values())
        manifest = run_job(acquire_per_target(sequence, args.output, turntable, cameras,
                                              simulated, cameras.placer(ask)), progress)
        warnings = cameras.warnings()
    finally:
        cameras.close()
        turntable.close()
    frames = len(load_imageset(manifest).frames)
    return {"imageset": str(manifest), "frames": frames,
            "summary": [f"{frames} frames in {manifest}"], "warnings": warnings}


def add_align_command(commands) -> None:
    p = commands.add_parser("align", help="closed-loop alignment (seed 000): measure the "
                            "offset, move the stage, until the optical centre is on the axis")
    p.add_argument("sequence", help="the sequence file with its alignment section")
    p.add_argument("--calib", required=True, help="a calibration file with the camera's "
                   "intrinsics (rotvis's, marked where the camera moved; or OpenCV's, ROS's "
                   "or Kalibr's, only read)")
    p.add_argument("--log", help="where to write every measurement (YAML; default "
                   "alignment_log.yaml beside the sequence)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")
    p.set_defaults(run=_align, interrupted="the log keeps every measurement made")


def _align(args, progress) -> dict:
    from pathlib import Path

    from core.acquisition.sequences import load_sequence
    from core.errors import InputError
    from core.files import check_writable, dump_yaml, write_atomically
    from core.formats.given import is_imported, read_given_calibration
    from core.jobs import run_job
    from core.procedures.alignment import align, stage_moved
    from core.project import CalibrationFile, moved_by_the_alignment
    from devices.registry import SequenceCameras, open_controller

    sequence = load_sequence(args.sequence)
    plan = sequence.alignment
    if plan is None:
        raise InputError("the sequence has no alignment section (stage, camera, target, "
                         "pan_deg, tolerance_mm)", args.sequence)
    given = read_given_calibration(args.calib, plan.camera)
    # what depends on where the camera stands is marked stale in rotvis's own file; a
    # file of another tool is only read
    calibration = None if is_imported(given) else CalibrationFile(args.calib)
    intrinsics = given.cameras.get(plan.camera)
    if intrinsics is None:
        raise InputError(f"holds no intrinsics of camera {plan.camera}", args.calib)
    model = intrinsics.model
    log_path = Path(args.log) if args.log else Path(args.sequence).with_name(
        "alignment_log.yaml")
    check_writable(log_path.parent)  # before the first move, not after the last
    table, stage_spec = sequence.turntable, plan.stage
    turntable = open_controller(table["driver"], table.get("port", ""))
    stage = cameras = None
    log: list[dict] = []
    try:
        stage = open_controller(stage_spec["driver"], stage_spec.get("port", ""))
        cameras = SequenceCameras(sequence.cameras, turntable, table["axes"], stage=stage,
                                  stage_axes=stage_spec["axes"], stage_camera=plan.camera)
        camera = cameras(plan.camera, plan.target)
        result = run_job(align(turntable, table["axes"]["pan"], stage, stage_spec["axes"],
                               camera, model, sequence.targets[plan.target], plan.angles_deg,
                               plan.tolerance_mm, plan.max_steps, sequence.settle_s,
                               stage_spec.get("signs"), log), progress)
    finally:
        if log:  # every measurement made, also when a device failed half way
            write_atomically(log_path, dump_yaml({"rotvis_alignment_log": 1,
                                                  "measurements": log}))
            if stage_moved(log, stage, stage_spec["axes"]) and calibration is not None:
                calibration.record_camera_moved(plan.camera,
                                                moved_by_the_alignment(plan.camera))
        for device in (cameras, stage, turntable):
            if device is not None:
                device.close()
    lines = [f"step {e['step']}: {e['distance_mm']:.3f} ± {e['distance_std_mm']:.3f} mm from "
             "the axis" for e in result.log]
    lines.append(("aligned: " if result.converged else "not aligned after "
                  f"{plan.max_steps} moves: ") + f"{result.distance_mm:.3f} mm (tolerance "
                 f"{plan.tolerance_mm:g} mm)")
    lines.append(f"wrote {log_path}")
    if len(result.log) > 1 and calibration is not None:
        lines.append(f"marked stale in {args.calib}: what depends on where the camera stood")
    return {"converged": result.converged, "distance_mm": result.distance_mm,
            "log": result.log, "summary": lines}
