"""The `rotvis` command line (FORMATS.md section 1).

Exit status: 0 on success, 2 for bad arguments or bad input (one line saying what
and where), 1 for anything else. Results go to standard output (`--json`: one JSON
object), progress and warnings to standard error.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import signal
import sys
import threading
import traceback
from pathlib import Path

from app.cli.arguments import number, separated_numbers
from app.cli.devices import add_acquire_command, add_align_command, add_device_commands
from app.cli.patterns import add_pattern_command
from app.cli.plan import add_plan_command
from app.cli.progress import TerminalProgress
from core import __version__
from core.errors import DeviceError, InputError, WorkerLost
from core.files import plain
from core.messages import summarised
from core.numbers import checked_number

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2
MOST_WORKERS = 256  # processes of a pool: far above the cores of any machine rotvis runs on
MOST_BLUR_PX = 50.0  # a twin image blurred more than this shows no target
MOST_GLARE, MOST_GLARE_PX = 100, 500.0  # highlights an image, a highlight's core (px)
MOST_ROUGHNESS_MM = 5.0  # a print's edges off by more than this are no longer a board's

EXPORT_FORMATS = """formats (lengths in mm, except urdf, tf and kalibr: metres):
  opencv      one camera's intrinsics as an OpenCV FileStorage (.yaml, .xml or .json)
                rotvis export calibration.yaml --format opencv -o main.yaml
  ros         one camera's ROS camera_info; --camera all: a folder with NAME.yaml a camera
                rotvis export calibration.yaml --format ros --camera all -o camera_info
  urdf        the rig as a URDF: link base (main at pan = tilt = 0), joints pan and tilt
              (the readings in radians), link main, the auxiliary cameras fixed to base
                rotvis export calibration.yaml --format urdf -o rig.urdf
  tf          every camera in frame base as a ROS 2 launch file of static transforms
                rotvis export calibration.yaml --format tf -o rig_tf.launch.yaml
  kalibr      a Kalibr camchain: cam0 main at pan = tilt = 0, then aux1, aux2, ...
                rotvis export calibration.yaml --format kalibr -o camchain.yaml
  opencv-rig  every camera in one FileStorage, NAME_R and NAME_T from the reference camera
                rotvis export calibration.yaml --format opencv-rig -o rig.yaml
"""


class _Parser(argparse.ArgumentParser):
    """argparse with rotvis's one-line errors (exit status 2)."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"rotvis: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rotvis", description="Calibration of rotating vision measurement "
                     "systems: a camera on a pan/tilt turntable.")
    parser.add_argument("--version", action="version", version=f"rotvis {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    from core.pipeline.registry import STEP_NAMES, STEPS

    p = commands.add_parser("batch", help="run every step the image set has frames for")
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="calibration file to write (merged "
                   "into if it exists)")
    p.add_argument("--steps", help=f"comma-separated steps to run (of: {', '.join(STEP_NAMES)})")
    _common_step_options(p)
    p.set_defaults(run=_cmd_batch)

    for step in STEPS:
        if step.name == "localize":
            _localize_command(commands, step)
        else:
            _step_command(commands, step)

    p = commands.add_parser("moved", help="say that a camera was moved on its stage: what "
                            "depends on where it stands becomes stale")
    p.add_argument("calibration", help="calibration.yaml")
    p.add_argument("--camera", default="main", help="the camera that moved (default main)")
    p.add_argument("--because", default="", help="what moved it (written into the file)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_cmd_moved)

    p = commands.add_parser("offset-pairs", help="seed 000's closed form on pixel pairs "
                            "(CSV)")
    p.add_argument("pairs", help="CSV: u1_before,v1_before,u2_before,v2_before,u1_after,"
                   "v1_after,u2_after,v2_after,distance_mm")
    for name in ("fx", "fy", "cx", "cy"):
        p.add_argument(f"--{name}", type=number(above=0) if name in ("fx", "fy") else number(),
                       required=True, help="intrinsics, px")
    p.add_argument("--angle", type=number(-180, 180), required=True,
                   help="the turn between the two "
                   "images, degrees (positive: the camera turned right)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_cmd_offset_pairs)

    add_plan_command(commands)

    from core.formats.export import FORMATS

    p = commands.add_parser("gui", help="the desktop application")
    p.add_argument("--sim", action="store_true", help="on the simulated rig (also the "
                   "default while no hardware is configured)")
    p.add_argument("--rig", help="the rig that the simulated rig shows (a rig description, "
                   "rig.yaml, as rotvis simulate --rig takes; default: the built-in rig)")
    p.add_argument("--screenshot", metavar="DIR", help="save PNGs of the main window and "
                   "of each wizard's first page into DIR, and exit")
    p.add_argument("--every-page", action="store_true", help="with --screenshot: walk every "
                   "wizard to its end on the simulated rig, a PNG of each page (minutes)")
    p.add_argument("--language", choices=["en", "zh_CN"], help="the language (default: the "
                   "one chosen in the application, else the system's; English for "
                   "screenshots)")
    p.set_defaults(run=_cmd_gui, interrupted="what the wizards took and wrote is kept")

    add_device_commands(commands)
    add_acquire_command(commands)
    add_align_command(commands)
    add_pattern_command(commands)

    p = commands.add_parser(
        "export", help="the calibration in another tool's format",
        formatter_class=argparse.RawDescriptionHelpFormatter, description=EXPORT_FORMATS)
    p.add_argument("calibration", help="calibration.yaml")
    p.add_argument("--format", required=True, choices=FORMATS)
    p.add_argument("-o", "--output", required=True, help="file to write (a folder for "
                   "--format ros --camera all)")
    p.add_argument("--camera", help="opencv and ros: the camera to export (default: main, or "
                   "the only camera); ros: 'all' for every camera, one file each in the "
                   "folder -o")
    p.add_argument("--allow-stale", action="store_true", help="export results that are "
                   "stale (their inputs changed since); the command then names them")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_cmd_export)

    p = commands.add_parser("report", help="an HTML page of a calibration file's results, "
                            "with their uncertainties, for the lab notebook")
    p.add_argument("calibration", help="calibration.yaml")
    p.add_argument("-o", "--output", help="HTML file to write (default: report.html beside "
                   "the calibration file)")
    p.add_argument("--reference", help="CSV of reference distances (from,to,distance_mm) "
                   "to compare the localized positions with")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_cmd_report)

    p = commands.add_parser("simulate", help="write a synthetic image set from the digital twin")
    p.add_argument("scenario", nargs="?", help="scenario name (see --list)")
    p.add_argument("-o", "--output", help="folder to write the image set into")
    p.add_argument("--seed", type=number(0, 2**32 - 1, whole=True),
                   help="random seed (default 0, or the plan's)")
    p.add_argument("--plan", metavar="PLAN.yaml", help="shoot this plan of rotvis plan chain "
                   "-o: its choices of shots (its scenario must be SCENARIO; its seed unless "
                   "--seed is given)")
    p.add_argument("--rig", help="a rig description (rig.yaml; default: the built-in rig, "
                   "which every simulated set carries as rig.yaml)")
    p.add_argument("--noise", type=number(0, 255), default=1.5, help="pixel noise, grey levels "
                   "(default 1.5)")
    p.add_argument("--blur", type=number(0, MOST_BLUR_PX), default=0.6,
                   help="optical blur, px (default 0.6)")
    p.add_argument("--exposure", type=number(above=0, high=100), default=1.0,
                   help="light gain (default 1; above "
                   "1 the white paper saturates)")
    p.add_argument("--vignetting", type=number(0, 0.99), default=0.0, help="light lost at "
                   "the image corners, 0 to 0.99 (default 0)")
    p.add_argument("--reading-noise", type=number(0, 180), help="turntable reading noise, degrees "
                   "(default: the rig's)")
    p.add_argument("--jpeg", type=number(1, 100, whole=True), metavar="QUALITY",
                   help="write the images as JPEG at this quality, 1 to 100 (default: PNG, "
                   "lossless)")
    p.add_argument("--defocus", type=number(0, MOST_BLUR_PX), default=0.0, metavar="PX",
                   help="defocus: radius of the blur disc, px (default 0)")
    p.add_argument("--motion-blur", type=number(0, MOST_BLUR_PX), default=0.0, metavar="PX",
                   help="how far the image moves during the exposure, px (default 0); the "
                   "truth is where the board is at mid-exposure")
    p.add_argument("--motion-direction", type=number(-360, 360), default=0.0, metavar="DEG",
                   help="its direction in the image, degrees from right towards down "
                   "(default 0)")
    p.add_argument("--glare", type=number(0, MOST_GLARE, whole=True), default=0, metavar="N",
                   help="specular highlights on the board in each image (default 0)")
    p.add_argument("--glare-size", type=number(above=0, high=MOST_GLARE_PX), default=12.0,
                   metavar="PX", help="radius of a highlight's core, px (default 12; a soft "
                   "halo beyond)")
    p.add_argument("--glare-peak", type=number(above=0, high=255), default=255.0,
                   metavar="GREY", help="light a highlight adds at its core, grey levels "
                   "(default 255: white)")
    p.add_argument("--roughness", type=number(0, MOST_ROUGHNESS_MM), default=0.0, metavar="MM",
                   help="the printed board's edges off by this much, RMS, mm (default 0)")
    p.add_argument("--roughness-scale", type=number(above=MOST_ROUGHNESS_MM / 100,
                                                    high=MOST_ROUGHNESS_MM * 10),
                   default=0.5, metavar="MM", help="the length along an edge over which its "
                   "roughness changes (correlation length), mm (default 0.5)")
    p.add_argument("--sweep", help="the pan sweep START:STOP:STEP in degrees")
    p.add_argument("--image-size", help="the main camera's image size WIDTHxHEIGHT (its "
                   "focal length and principal point scale with it)")
    p.add_argument("--workers", type=number(1, MOST_WORKERS, whole=True),
                   help="rendering processes (default: every core)")
    p.add_argument("--list", action="store_true", help="name the scenarios and exit")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")
    p.set_defaults(run=_cmd_simulate)
    return parser


def _step_command(commands, step) -> None:
    """A command that runs one step of the batch on an image set into a calibration file."""
    p = commands.add_parser(step.name, help=step.title)
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="calibration file to write (merged "
                   "into if it exists)")
    if step.name == "intrinsics":
        p.add_argument("--camera", action="append", help="calibrate only this camera "
                       "(repeatable)")
    _common_step_options(p)
    p.set_defaults(run=lambda args, progress: _run_steps(args, progress, [step.name]))


def _localize_command(commands, step) -> None:
    """`rotvis localize`: the positions into a CSV (and against reference distances)."""
    p = commands.add_parser(step.name, help=step.title)
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="positions CSV to write "
                   "(position,x_mm,y_mm,z_mm,radial_std_mm,frames,rms_px)")
    p.add_argument("--reference", help="CSV of reference distances (from,to,distance_mm) "
                   "to compare with")
    p.add_argument("--comparison", help="where to write the comparison (default: "
                   "OUTPUT_reference.csv beside the output)")
    _common_step_options(p)
    p.set_defaults(run=_cmd_localize)


def _common_step_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--calib", help="earlier results (a calibration file of rotvis, or "
                   "OpenCV's, ROS's or Kalibr's intrinsics and rig); wins over the manifest's")
    p.add_argument("--allow-stale", action="store_true", help="use earlier results that are "
                   "stale (their inputs changed since); the new results then say so")
    p.add_argument("--model", choices=("standard", "radtan", "rational"), default="standard",
                   help="distortion model: standard = k1 k2 p1 p2 k3 (default), radtan = "
                   "k1 k2 p1 p2 with k3 held at 0 (what a Kalibr camchain takes), "
                   "rational = 8")
    p.add_argument("--fix-principal-point", action="store_true",
                   help="keep the principal point at the image centre")
    p.add_argument("--fix-aspect-ratio", action="store_true", help="fx = fy")
    p.add_argument("--keep-outliers", action="store_true", help="do not reject outlier views")
    p.add_argument("--sequential", action="store_true", help="keep each step's own fit, "
                   "without the joint adjustment of every frame (for comparison)")
    p.add_argument("--workers", type=number(1, MOST_WORKERS, whole=True),
                   help="detection processes (default: every core)")
    p.add_argument("--no-cache", action="store_true", help="do not use the detection cache")
    p.add_argument("--allow-outside", action="store_true", help="read the files the manifest "
                   "names outside its folder (absolute paths, .., links out of it); a warning "
                   "names them")
    p.add_argument("--json", action="store_true", help="print the results as one JSON object")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not args.command:
        parser.print_help()
        return EXIT_OK
    progress = TerminalProgress(enabled=not getattr(args, "quiet", False))
    try:
        with _ended_like_ctrl_c():
            try:
                result = args.run(args, progress)
            finally:
                progress.close()
    except InputError as exc:
        progress.end_line()
        print(f"rotvis: error: {exc}", file=sys.stderr)
        _print_notes(exc)
        return EXIT_BAD_INPUT
    except DeviceError as exc:  # the hardware's: one line, what it said included
        progress.end_line()
        print(f"rotvis: device error: {exc}", file=sys.stderr)
        _print_notes(exc)
        return EXIT_FAILURE
    except WorkerLost as exc:
        progress.end_line()
        print(f"rotvis: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt as exc:
        progress.end_line()
        print(f"rotvis: interrupted; {getattr(args, 'interrupted', 'nothing was written')}",
              file=sys.stderr)
        _print_notes(exc)
        return EXIT_FAILURE
    except OSError as exc:  # the disk full, a folder read-only or forbidden: one line
        progress.end_line()
        print(f"rotvis: error: {_os_error_line(exc)}", file=sys.stderr)
        return EXIT_FAILURE
    except Exception as exc:  # a defect or an environment failure: say so, with the trace
        progress.end_line()
        traceback.print_exc()
        print(f"rotvis: internal error: {exc}", file=sys.stderr)
        _print_notes(exc)
        return EXIT_FAILURE
    for warning in summarised(result.get("warnings", [])):  # --json keeps them all
        print(f"rotvis: warning: {warning}", file=sys.stderr)
    if getattr(args, "json", False):
        shown = plain({k: v for k, v in result.items() if k != "summary"})
        print(json.dumps(_finite_or_null(shown), indent=2))
    else:
        for line in result.get("summary", []):
            print(line)
    return EXIT_OK


def _print_notes(exc: BaseException) -> None:
    """What was done on the way out, one line each: the axes a move left in motion,
    halted (`core.acquisition.motion.halted_if_left`), or why they could not be."""
    for note in getattr(exc, "__notes__", ()):
        print(f"rotvis: {note}", file=sys.stderr)


def _os_error_line(exc: OSError) -> str:
    """An OS error as one sentence naming its file: 'FILE: WHY'."""
    reason = exc.strerror or str(exc)
    return f"{exc.filename}: {reason}" if exc.filename else reason


@contextlib.contextmanager
def _ended_like_ctrl_c():
    """While inside, SIGTERM and SIGHUP (a kill, a closed terminal) end the command as
    Ctrl-C does: its pools shut down, nothing half written, one line saying so (they
    ended it on the spot, the workers living on)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    names = [name for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name)]
    previous = {name: signal.signal(getattr(signal, name), interrupt) for name in names}
    try:
        yield
    finally:
        for name, handler in previous.items():
            signal.signal(getattr(signal, name), handler)


def _finite_or_null(value):
    """JSON has no NaN: an undetermined standard deviation is written as null."""
    if isinstance(value, dict):
        return {k: _finite_or_null(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite_or_null(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


# --- commands: each returns {"summary": [lines], "warnings": [...], ...results} ----------

def _cmd_gui(args, progress) -> dict:
    from app.gui.launch import run_gui
    from core.twin.rig import load_rig

    rig = load_rig(args.rig) if args.rig else None  # a bad file is said before Qt starts
    status = run_gui(screenshot_dir=args.screenshot, simulated=args.sim,
                     language=args.language, every_page=args.every_page, rig=rig)
    summary = [f"screenshots in {args.screenshot}"] if args.screenshot else []
    if status:
        raise InputError(f"the application ended with status {status}")
    return {"summary": summary}


def _cmd_batch(args, progress) -> dict:
    steps = [s.strip() for s in args.steps.split(",") if s.strip()] if args.steps else None
    return _run_steps(args, progress, steps)


def _run_steps(args, progress, steps: list[str] | None):
    """Run `steps` on args.imageset over the output file's calibration and the supplied
    one, and commit the results (and the supplied sections they came from) to it."""
    from core.project import CalibrationFile

    output = CalibrationFile(_checked_output(args.output))
    batch, supplied, truth = _batch(args, progress, steps, output.read())
    written = output.commit([*supplied.sections(), *batch.sections])
    warnings = batch.warnings + ([written.note] if written.note else [])
    return _results(batch, written.path, warnings, truth)


def _checked_output(path: str) -> Path:
    """The output file `path`, its folder checked for writing before the work, not after
    it (`core.files.check_writable`)."""
    from core.files import check_writable

    output = Path(path)
    check_writable(output.parent)
    return output


def _batch(args, progress, steps: list[str] | None, existing):
    """Run the steps on args.imageset over `existing` results and the supplied ones;
    returns (the BatchReport, the supplied calibration, the truth of a simulated set or
    None)."""
    from core.detection.images import DetectionCache
    from core.formats.imageset import load_imageset
    from core.jobs import run_job
    from core.pipeline.batch import run_batch, supplied_calibration
    from core.pipeline.context import RunOptions
    from core.procedures.intrinsics import IntrinsicsOptions
    from core.twin.truth import load_truth

    imageset = load_imageset(args.imageset, args.allow_outside)
    supplied = supplied_calibration(imageset, args.calib)
    cameras = getattr(args, "camera", None)
    options = RunOptions(
        intrinsics=IntrinsicsOptions(model=args.model,
                                     fix_principal_point=args.fix_principal_point,
                                     fix_aspect_ratio=args.fix_aspect_ratio,
                                     reject_outliers=not args.keep_outliers),
        cameras=tuple(cameras) if cameras else None, workers=args.workers,
        cache_folder=None if args.no_cache else str(DetectionCache.default_folder()),
        sequential=args.sequential, allow_stale=args.allow_stale, by=f"rotvis {args.command}")
    batch = run_job(run_batch(imageset, existing.merged_with(supplied), steps, options),
                    progress)
    truth = load_truth(imageset.folder) if imageset.simulated else None
    return batch, supplied, truth


def _cmd_localize(args, progress) -> dict:
    """`rotvis localize`: the positions as CSV (and against reference distances)."""
    from core.calibration.document import Calibration
    from core.files import write_atomically
    from core.formats.positions import (
        comparison_csv,
        positions_csv,
        read_reference_distances,
        reference_comparison,
    )

    output = _checked_output(args.output)
    references = read_reference_distances(args.reference) if args.reference else None
    comparison_path = (_checked_output(args.comparison) if args.comparison else
                       output.with_name(f"{output.stem}_reference.csv"))
    batch, _, truth = _batch(args, progress, ["localize"], Calibration())
    located = batch.steps["localize"].section("localization")
    result = _results(batch, output, batch.warnings, truth)
    rows = (reference_comparison(located, references) if references is not None
            else None)  # before writing anything: a bad reference file leaves no file
    write_atomically(output, positions_csv(located.positions))
    if rows is not None:
        write_atomically(comparison_path, comparison_csv(rows))
        result["reference_comparison"] = [r.to_document() for r in rows]
        result["summary"][-1:-1] = _reference_summary(rows) + [f"wrote {comparison_path}"]
    return result


def _results(batch, output: Path, warnings: list[str], truth) -> dict:
    """The results as JSON (the sections written, as in the calibration file) and as
    summary lines (each section's summary); beside the truth for a simulated set."""
    from core.calibration.document import HEADER as FILE_HEADER
    from core.calibration.document import Calibration, calibration_document
    from core.pipeline.registry import step_named
    from core.reporting.text import summary_lines

    images = [{"image": d.image, "found": d.found, "points": len(d.ids),
               **({"reason": d.reason} if not d.found else {})}
              for result in batch.steps.values() for d in result.detections]
    summary = []
    if images:
        summary.append(f"target found in {sum(i['found'] for i in images)} of {len(images)} "
                       "images")
    computed = Calibration().with_results(batch.sections)
    for name in batch.steps:
        for shown in step_named(name).summarize(
                Calibration().with_results(batch.steps[name].sections), truth):
            summary += summary_lines(shown)
    summary.append(f"wrote {output}")
    sections = {k: v for k, v in calibration_document(computed, output.parent).items()
                if k not in FILE_HEADER}
    return {"output": str(output), **sections, "images": images, "warnings": warnings,
            "summary": summary}


def _reference_summary(rows) -> list[str]:
    """Seed 001's Table 2: measured distances against the reference ones."""
    import numpy as np

    lines = ["against the reference distances (mm):",
             f"  {'from':<8} {'to':<8} {'reference':>10} {'measured':>10} {'error':>8} "
             f"{'± std':>7}"]
    lines += [f"  {r.start:<8} {r.end:<8} {r.reference_mm:10.3f} {r.measured_mm:10.3f}"
              f" {r.error_mm:+8.3f} {r.std_mm:7.3f}" for r in rows]
    lines.append(f"  mean absolute error {np.mean([abs(r.error_mm) for r in rows]):.3f} mm")
    return lines


def _cmd_moved(args, progress) -> dict:
    """`rotvis moved`: a camera moved on its stage; what depends on its place is stale."""
    from core.project import CalibrationFile, moved_as_said

    because = args.because.strip() or moved_as_said(args.camera)
    written = CalibrationFile(args.calibration).record_camera_moved(args.camera, because)
    stale = [s.label for s in written.calibration.sections() if s.is_stale]
    return {"output": str(written.path), "stale": stale,
            "summary": [f"now stale: {', '.join(stale) or 'nothing'}", f"wrote {written.path}"]}


def _cmd_export(args, progress) -> dict:
    from core.calibration.document import load_calibration
    from core.files import check_folder_writable
    from core.formats.export import ALL_CAMERAS, CAMERA_FORMATS
    from core.pipeline.exporting import export_checked

    calibration = load_calibration(args.calibration)
    if args.camera == ALL_CAMERAS:  # a folder of files
        check_folder_writable(args.output)
    else:
        _checked_output(args.output)
    camera = args.camera
    if args.format in CAMERA_FORMATS and camera is None:
        names = list(calibration.cameras)
        camera = "main" if "main" in names else names[0] if len(names) == 1 else None
        if camera is None:
            raise InputError(f"holds several cameras ({', '.join(names) or 'none'}): choose "
                             "one with --camera", args.calibration)
    written, stale = export_checked(calibration, args.format, args.output, camera,
                                    where=args.calibration, allow_stale=args.allow_stale)
    what = {None: "the rig", ALL_CAMERAS: "every camera"}.get(camera, f"camera {camera}")
    return {"output": args.output, "camera": camera, "format": args.format,
            "files": [str(p) for p in written],
            "summary": [f"wrote {p} ({args.format}, {what})" for p in written],
            "warnings": [f"{s.label}: stale since {s.validity.stale_since} "
                         f"({s.validity.stale_because}), exported as allowed (--allow-stale)"
                         for s in stale]}


def _cmd_report(args, progress) -> dict:
    """`rotvis report`: the calibration file as one self-contained HTML page."""
    from core.calibration.document import load_calibration
    from core.reporting.report import write_calibration_report

    calibration = load_calibration(args.calibration)
    output = _checked_output(args.output
                             or str(Path(args.calibration).with_name("report.html")))
    comparison = None
    if args.reference:
        from core.formats.positions import read_reference_distances, reference_comparison

        references = read_reference_distances(args.reference)
        if calibration.localization is None:
            raise InputError("holds no localized positions to compare with the reference "
                             "distances", args.calibration)
        comparison = reference_comparison(calibration.localization, references)
    write_calibration_report(output, calibration, args.calibration, comparison)
    return {"output": str(output), "summary": [f"wrote {output}"]}


def _cmd_simulate(args, progress) -> dict:
    from core.twin.scenarios import SCENARIOS, simulate

    if args.list:
        return {"scenarios": {n: s.description for n, s in SCENARIOS.items()},
                "summary": [f"{n:12s} {s.description}" for n, s in SCENARIOS.items()]}
    if not args.scenario or not args.output:
        raise InputError("give a scenario and -o DIR (or --list)")
    from core.jobs import run_job
    from core.twin.photographic import Effects
    from core.twin.rig import load_rig
    from core.twin.scenarios import SimulationOptions

    options = SimulationOptions(noise_std=args.noise, blur_sigma_px=args.blur,
                                exposure=args.exposure, vignetting=args.vignetting,
                                reading_noise_deg=args.reading_noise,
                                sweep_deg=separated_numbers(args.sweep, ":", 3, "--sweep"),
                                image_size=separated_numbers(args.image_size, "x", 2,
                                                             "--image-size", int),
                                workers=args.workers, jpeg_quality=args.jpeg,
                                effects=Effects(defocus_px=args.defocus,
                                                motion_px=args.motion_blur,
                                                motion_deg=args.motion_direction,
                                                glare_count=args.glare,
                                                glare_px=args.glare_size,
                                                glare_peak=args.glare_peak,
                                                roughness_mm=args.roughness,
                                                roughness_scale_mm=args.roughness_scale))
    seed = args.seed
    if args.plan:
        from dataclasses import replace

        from core.planning.scenario import load_plan

        plan = load_plan(args.plan)
        if plan.scenario != args.scenario:
            raise InputError(f"is a plan of the {plan.scenario} scenario, not of "
                             f"{args.scenario}", args.plan)
        options = replace(options, choices=plan.choices)
        seed = plan.seed if args.seed is None else args.seed
    rig = load_rig(args.rig) if args.rig else None
    written = run_job(simulate(args.scenario, args.output, seed or 0, options, rig), progress)
    return {"output": str(written), "scenario": args.scenario, "seed": seed or 0,
            "summary": [f"wrote {written}"]}


def _cmd_offset_pairs(args, progress) -> dict:
    import numpy as np

    from core.procedures.offset_closed_form import distance_from_pairs

    columns = ("u1_before", "v1_before", "u2_before", "v2_before", "u1_after", "v1_after",
               "u2_after", "v2_after", "distance_mm")
    rows = _read_csv(args.pairs, columns)
    if not rows:
        raise InputError("no pairs in the file", args.pairs)
    data = np.array(rows)
    centre, focal = np.array([args.cx, args.cy]), np.array([args.fx, args.fy])
    if abs(args.angle) < 1e-9:
        raise InputError("--angle must not be zero: the closed form needs a turn")
    norm = [(data[:, k:k + 2] - centre) / focal for k in (0, 2, 4, 6)]
    per_pair = distance_from_pairs(norm[0], norm[1], norm[2], norm[3], data[:, 8], args.angle)
    summary = [f"pair {k + 1}: l = {v:.2f} mm" for k, v in enumerate(per_pair)]
    summary.append(f"mean: {per_pair.mean():.2f} mm over {len(per_pair)} pairs")
    return {"per_pair_mm": per_pair, "mean_mm": float(per_pair.mean()), "summary": summary}


def _read_csv(path: str, columns: tuple[str, ...]) -> list[list[float]]:
    """Rows of finite numbers under a header that has `columns` (any order, more
    allowed); a column ending in _mm holds positive lengths."""
    import csv

    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            missing = [c for c in columns if c not in (reader.fieldnames or [])]
            if missing:
                raise InputError(f"the header lacks {', '.join(missing)}", path)
            rows = []
            for line, row in enumerate(reader, start=2):
                rows.append([checked_number(row[c], f"{path}:{line}: {c}",
                                            above=0.0 if c.endswith("_mm") else None)
                             for c in columns])
            return rows
    except FileNotFoundError:
        raise InputError("file not found", path) from None
    except UnicodeDecodeError:
        raise InputError("not a text (CSV) file", path) from None
