"""The `rotvis` command line (FORMATS.md section 1).

Exit status: 0 on success, 2 for bad arguments or bad input (one line saying what
and where), 1 for anything else. Results go to standard output (`--json`: one JSON
object), progress and warnings to standard error.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import traceback
from pathlib import Path

from app.cli.devices import add_acquire_command, add_align_command, add_device_commands
from app.cli.patterns import add_pattern_command
from app.cli.progress import TerminalProgress
from core import __version__
from core.errors import DeviceError, InputError
from core.files import plain

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    """argparse with rotvis's one-line errors (exit status 2)."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"rotvis: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="rotvis", description="Calibration of rotating vision measurement "
                     "systems: a camera on a pan/tilt turntable.")
    parser.add_argument("--version", action="version", version=f"rotvis {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    from core.pipeline import STEPS

    p = commands.add_parser("batch", help="run every step the image set has frames for")
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="calibration file to write (merged "
                   "into if it exists)")
    p.add_argument("--steps", help=f"comma-separated steps to run (of: {', '.join(STEPS)})")
    _common_step_options(p)
    p.set_defaults(run=_cmd_batch)

    p = commands.add_parser("intrinsics", help="camera intrinsics by Zhang's method")
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="calibration file to write (merged "
                   "into if it exists)")
    p.add_argument("--camera", action="append", help="calibrate only this camera (repeatable)")
    _common_step_options(p)
    p.set_defaults(run=_cmd_intrinsics)

    _step_command(commands, "rig", "the auxiliary cameras' poses in aux1 (rig shots) and "
                  "the main camera's (register shots)")
    _step_command(commands, "axes", "the turntable's pan and tilt axes from the auxiliary "
                  "cameras (seed 001)")
    _step_command(commands, "offset", "optical centre to pan axis (seed 000): distance, "
                  "direction, the move, and the check after it")

    p = commands.add_parser("localize", help="targets located all around the rig (seed 001), "
                            "through the calibrated axes")
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="positions CSV to write "
                   "(position,x_mm,y_mm,z_mm,std_mm,frames,rms_px)")
    p.add_argument("--reference", help="CSV of reference distances (from,to,distance_mm) "
                   "to compare with")
    p.add_argument("--comparison", help="where to write the comparison (default: "
                   "OUTPUT_reference.csv beside the output)")
    _common_step_options(p)
    p.set_defaults(run=_cmd_localize)

    p = commands.add_parser("offset-pairs", help="seed 000's closed form on pixel pairs "
                            "(CSV)")
    p.add_argument("pairs", help="CSV: u1_before,v1_before,u2_before,v2_before,u1_after,"
                   "v1_after,u2_after,v2_after,distance_mm")
    for name in ("fx", "fy", "cx", "cy"):
        p.add_argument(f"--{name}", type=float, required=True, help="intrinsics, px")
    p.add_argument("--angle", type=float, required=True, help="the turn between the two "
                   "images, degrees (positive: the camera turned right)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=_cmd_offset_pairs)

    p = commands.add_parser("plan", help="which sweep reaches the accuracy wanted")
    plans = p.add_subparsers(dest="what", metavar="PROCEDURE", parser_class=_Parser,
                             required=True)
    q = plans.add_parser("offset", help="the sweep for the optical-centre offset")
    q.add_argument("--calib", help="take the main camera's intrinsics from this file")
    q.add_argument("--camera", default="main", help="camera in --calib (default main)")
    q.add_argument("--f", type=float, default=1700.0, help="focal length, px (default 1700)")
    q.add_argument("--image-size", default="1224x1025", help="WIDTHxHEIGHT (default 1224x1025)")
    q.add_argument("--board", default="11x8", help="chessboard inner corners (default 11x8)")
    q.add_argument("--spacing-mm", type=float, default=15.0, help="square size (default 15)")
    q.add_argument("--distance-mm", type=float, default=850.0, help="board distance (850)")
    q.add_argument("--noise-px", type=float, default=0.29, help="corner noise, px (0.29)")
    q.add_argument("--offset-mm", type=float, default=50.0, help="a guess of the offset (50)")
    q.add_argument("--reading-noise-deg", type=float, default=0.003, help="the turntable's "
                   "reading noise, deg (0.003; calibration.yaml's turntable section has it "
                   "once the axes are calibrated)")
    q.add_argument("--accuracy-mm", type=float, required=True, help="the distance's one-sigma "
                   "uncertainty wanted, mm")
    q.add_argument("--json", action="store_true", help="print the result as JSON")
    q.set_defaults(run=_cmd_plan_offset)

    from core.formats.export import FORMATS

    p = commands.add_parser("gui", help="the desktop application")
    p.add_argument("--sim", action="store_true", help="on the simulated rig (also the "
                   "default while no hardware is configured)")
    p.add_argument("--screenshot", metavar="DIR", help="save PNGs of the main window and "
                   "of each wizard's first page into DIR, and exit")
    p.add_argument("--every-page", action="store_true", help="with --screenshot: walk every "
                   "wizard to its end on the simulated rig, a PNG of each page (minutes)")
    p.add_argument("--language", choices=["en", "zh_CN"], help="the language (default: the "
                   "one chosen in the application, else the system's; English for "
                   "screenshots)")
    p.set_defaults(run=_cmd_gui)

    add_device_commands(commands)
    add_acquire_command(commands)
    add_align_command(commands)
    add_pattern_command(commands)

    p = commands.add_parser("export", help="a camera's intrinsics in another tool's format")
    p.add_argument("calibration", help="calibration.yaml")
    p.add_argument("--format", required=True, choices=FORMATS)
    p.add_argument("-o", "--output", required=True, help="file to write")
    p.add_argument("--camera", help="camera to export (default: main, or the only camera)")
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
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--rig", help="a rig description (rig.yaml; default: the built-in rig, "
                   "which every simulated set carries as rig.yaml)")
    p.add_argument("--noise", type=float, default=1.5, help="pixel noise, grey levels "
                   "(default 1.5)")
    p.add_argument("--blur", type=float, default=0.6, help="optical blur, px (default 0.6)")
    p.add_argument("--exposure", type=float, default=1.0, help="light gain (default 1; above "
                   "1 the white paper saturates)")
    p.add_argument("--vignetting", type=float, default=0.0, help="light lost at the image "
                   "corners, 0 to <1 (default 0)")
    p.add_argument("--reading-noise", type=float, help="turntable reading noise, degrees "
                   "(default: the rig's)")
    p.add_argument("--sweep", help="the pan sweep START:STOP:STEP in degrees")
    p.add_argument("--image-size", help="the main camera's image size WIDTHxHEIGHT (its "
                   "focal length and principal point scale with it)")
    p.add_argument("--workers", type=int, help="rendering processes (default: every core)")
    p.add_argument("--list", action="store_true", help="name the scenarios and exit")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress on standard error")
    p.set_defaults(run=_cmd_simulate)
    return parser


def _step_command(commands, name: str, description: str) -> None:
    """A command that runs one step of the batch on an image set."""
    p = commands.add_parser(name, help=description)
    p.add_argument("imageset", help="imageset.yaml or the folder holding it")
    p.add_argument("-o", "--output", required=True, help="calibration file to write (merged "
                   "into if it exists)")
    _common_step_options(p)
    p.set_defaults(run=lambda args, progress: _run_steps(args, progress, [name]))


def _common_step_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--calib", help="earlier results (a calibration file); wins over the "
                   "manifest's")
    p.add_argument("--model", choices=("standard", "rational"), default="standard",
                   help="distortion model: standard = k1 k2 p1 p2 k3 (default), rational = 8")
    p.add_argument("--fix-principal-point", action="store_true",
                   help="keep the principal point at the image centre")
    p.add_argument("--fix-aspect-ratio", action="store_true", help="fx = fy")
    p.add_argument("--keep-outliers", action="store_true", help="do not reject outlier views")
    p.add_argument("--workers", type=int, help="detection processes (default: every core)")
    p.add_argument("--no-cache", action="store_true", help="do not use the detection cache")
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
        result = args.run(args, progress)
    except InputError as exc:
        progress.end_line()
        print(f"rotvis: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except DeviceError as exc:  # the hardware's: one line, what it said included
        progress.end_line()
        print(f"rotvis: device error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        progress.end_line()
        print(f"rotvis: interrupted; {getattr(args, 'interrupted', 'nothing was written')}",
              file=sys.stderr)
        return EXIT_FAILURE
    except Exception as exc:  # a defect or an environment failure: say so, with the trace
        progress.end_line()
        traceback.print_exc()
        print(f"rotvis: internal error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    for warning in result.get("warnings", []):
        print(f"rotvis: warning: {warning}", file=sys.stderr)
    if getattr(args, "json", False):
        shown = plain({k: v for k, v in result.items() if k != "summary"})
        print(json.dumps(_finite_or_null(shown), indent=2))
    else:
        for line in result.get("summary", []):
            print(line)
    return EXIT_OK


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

    status = run_gui(screenshot_dir=args.screenshot, simulated=args.sim,
                     language=args.language, every_page=args.every_page)
    summary = [f"screenshots in {args.screenshot}"] if args.screenshot else []
    if status:
        raise InputError(f"the application ended with status {status}")
    return {"summary": summary}


def _cmd_batch(args, progress) -> dict:
    steps = [s.strip() for s in args.steps.split(",") if s.strip()] if args.steps else None
    return _run_steps(args, progress, steps)


def _cmd_intrinsics(args, progress) -> dict:
    return _run_steps(args, progress, ["intrinsics"], cameras=args.camera)


def _run_steps(args, progress, steps: list[str] | None, cameras: list[str] | None = None):
    from core.calibration.document import load_calibration, save_calibration

    output = _checked_output(args.output)
    existing = load_calibration(output) if output.exists() else {}
    batch, truth = _batch(args, progress, steps, existing, cameras)
    save_calibration(output, batch.calibration)
    return _results(batch.steps, output, batch.warnings, truth)


def _checked_output(path: str) -> Path:
    output = Path(path)
    if not output.absolute().parent.is_dir():  # say so before the work, not after it
        raise InputError("the folder to write into does not exist", str(output.parent))
    return output


def _batch(args, progress, steps: list[str] | None, existing: dict,
           cameras: list[str] | None = None):
    """Run the steps on args.imageset over `existing` results and the supplied ones;
    returns (the BatchReport, the truth of a simulated set or None)."""
    from core.calibration.document import load_calibration, merge_calibration
    from core.detection.images import DetectionCache
    from core.formats.imageset import load_imageset
    from core.jobs import run_job
    from core.pipeline import run_batch, supplied_calibration
    from core.procedures.intrinsics import IntrinsicsOptions

    if args.workers is not None and args.workers < 1:
        raise InputError("--workers must be at least 1")
    imageset = load_imageset(args.imageset)
    base = merge_calibration(existing, supplied_calibration(imageset, args.calib))
    options = IntrinsicsOptions(model=args.model, fix_principal_point=args.fix_principal_point,
                                fix_aspect_ratio=args.fix_aspect_ratio,
                                reject_outliers=not args.keep_outliers)
    cache = None if args.no_cache else str(DetectionCache.default_folder())
    batch = run_job(run_batch(imageset, steps, base, options, args.workers, cache, cameras),
                    progress)
    truth_file = imageset.folder / "truth.yaml"
    truth = (load_calibration(truth_file) if "simulated" in imageset.extra
             and truth_file.is_file() else None)
    return batch, truth


def _cmd_localize(args, progress) -> dict:
    """`rotvis localize`: the positions as CSV (and against reference distances)."""
    from core.files import write_atomically
    from core.procedures.localize import (
        comparison_csv,
        positions_csv,
        read_reference_distances,
        reference_comparison,
    )

    output = _checked_output(args.output)
    references = read_reference_distances(args.reference) if args.reference else None
    comparison_path = (_checked_output(args.comparison) if args.comparison else
                       output.with_name(f"{output.stem}_reference.csv"))
    batch, truth = _batch(args, progress, ["localize"], {})
    section = batch.calibration["localization"]
    result = _results(batch.steps, output, batch.warnings, truth)
    rows = (reference_comparison(section["positions"], references) if references is not None
            else None)  # before writing anything: a bad reference file leaves no file
    write_atomically(output, positions_csv(section["positions"]))
    if rows is not None:
        write_atomically(comparison_path, comparison_csv(rows))
        result["reference_comparison"] = rows
        result["summary"][-1:-1] = _reference_summary(rows) + [f"wrote {comparison_path}"]
    return result


def _results(reports: dict, output: Path, warnings: list[str], truth: dict | None) -> dict:
    """The results as JSON and as summary lines; beside the truth for a simulated set."""
    import numpy as np

    from core.procedures.intrinsics import DIST_NAMES

    cameras, summary = {}, []
    intrinsics = reports.get("intrinsics")
    images = [{"image": d.image, "found": d.found, "points": len(d.ids),
               **({"reason": d.reason} if not d.found else {})}
              for report in reports.values() for d in report.detections]
    if images:
        summary.append(f"target found in {sum(i['found'] for i in images)} of {len(images)} "
                       "images")
    for name, r in (intrinsics.intrinsics.items() if intrinsics else []):
        k, std = r.camera.camera_matrix, r.camera_matrix_std_px
        cameras[name] = {
            "image_size": list(r.camera.image_size),
            "fx": k[0, 0], "fy": k[1, 1], "cx": k[0, 2], "cy": k[1, 2],
            "std_px": std, "dist_coeffs": r.camera.dist_coeffs,
            "dist_coeffs_std": r.dist_coeffs_std, "rms_px": r.rms_px,
            "views_used": r.views_used, "rejected_views": r.rejected_views,
            "coverage_fraction": r.coverage.covered_fraction,
        }
        w, h = r.camera.image_size
        summary.append(f"camera {name}: {w}x{h}, {r.views_used} views used"
                       f"{f', {len(r.rejected_views)} rejected' if r.rejected_views else ''}, "
                       f"RMS {r.rms_px:.3f} px")
        true_k = (np.asarray(truth["cameras"][name]["camera_matrix"])
                  if truth and name in truth.get("cameras", {}) else None)
        entries = (("fx", (0, 0)), ("fy", (1, 1)), ("cx", (0, 2)), ("cy", (1, 2)))
        summary.append("  " + "  ".join(
            f"{key} {k[i, j]:.2f} ± {std[key]:.2f}"
            + (f" (true {true_k[i, j]:.2f})" if true_k is not None else "")
            for key, (i, j) in entries))
        if true_k is not None:
            cameras[name]["truth"] = {key: true_k[i, j] for key, (i, j) in entries}
        summary.append("  " + "  ".join(f"{n} {v:.5f} ± {s:.5f}" for n, v, s in
                                        zip(DIST_NAMES, r.camera.dist_coeffs, r.dist_coeffs_std,
                                            strict=False)))
        summary.append(f"  coverage: {r.coverage.covered_fraction:.0%} of the image "
                       f"({r.coverage.grid[0]}x{r.coverage.grid[1]} cells)")
        summary.extend(f"    {row}" for row in r.coverage.text())
    result = {"output": str(output), "cameras": cameras, "images": images}
    if "rig" in reports:
        rig = reports["rig"].sections
        result["rig"] = rig
        summary.extend(_rig_summary(rig, truth))
    for step, key, describe in (("axes", "turntable", _axes_summary),
                                ("offset", "offset", _offset_summary),
                                ("localize", "localization", _localization_summary)):
        if step in reports:
            result[key] = reports[step].sections[key]
            summary.extend(describe(result[key], truth))
    summary.append(f"wrote {output}")
    return {**result, "warnings": warnings, "summary": summary}


def _rig_summary(sections: dict, truth: dict | None) -> list[str]:
    """Each placed camera's pose, its uncertainty, and its error when the truth is known."""
    import numpy as np

    from core.geometry.kinematics import Pose
    from core.procedures.rig import rotation_error_deg

    def against(name: str, entry: dict, true: dict | None) -> str:
        line = (f"  {name}: t = [{', '.join(f'{v:.2f}' for v in entry['t'])}] mm, "
                f"± {entry['rotation_std_deg']:.4f} deg, ± {entry['translation_std_mm']:.3f} "
                f"mm, RMS {entry['rms_px']:.3f} px")
        if true:
            found, real = Pose(entry["R"], entry["t"]), Pose(true["R"], true["t"])
            line += (f" (off the truth by {rotation_error_deg(found, real):.4f} deg, "
                     f"{np.linalg.norm(found.t - real.t):.3f} mm)")
        return line

    lines = []
    placed = {n: c["pose_in_reference"] for n, c in sections.get("cameras", {}).items()}
    if placed:
        lines.append(f"rig, in {sections['rig_reference']} ({sections['rig']['shots']} shots, "
                     f"RMS {sections['rig']['rms_px']:.3f} px):")
        for name, entry in placed.items():
            true = ((truth or {}).get("cameras", {}).get(name, {}).get("pose_in_reference"))
            lines.append(against(name, entry, true))
    if "main_in_reference" in sections:
        lines.append(f"main camera at pan = tilt = 0, from {sections['main_in_reference']['shots']}"
                     " register shots:")
        lines.append(against("main", sections["main_in_reference"],
                             (truth or {}).get("main_in_reference")))
    return lines


def _axes_summary(table: dict, truth: dict | None) -> list[str]:
    """The axes, their uncertainties and diagnostics (and the truth, for the twin)."""
    import numpy as np

    from core.geometry.kinematics import Axis, Pose
    from core.procedures.axes import direction_error_deg, position_error_mm

    true = (truth or {}).get("turntable")

    def axis_line(name: str, axis: dict, real: dict | None, to_frame: Pose | None) -> str:
        line = f"  {name}: direction [{', '.join(f'{v:.5f}' for v in axis['direction'])}]"
        if "direction_std_deg" in axis:
            line += f" ± {axis['direction_std_deg']:.4f} deg"
        line += f", point [{', '.join(f'{v:.2f}' for v in axis['point'])}]"
        if "point_std_mm" in axis:
            line += f" ± {axis['point_std_mm']:.3f} mm"
        line += f"; off its circles by {axis['rms_mm']:.3f} mm RMS"
        if real is not None and to_frame is not None:
            found = Axis(axis["direction"], axis["point"])
            real_axis = Axis(real["direction"], real["point"]).moved(to_frame)
            line += (f" (off the truth by {direction_error_deg(found, real_axis):.4f} deg, "
                     f"{position_error_mm(found, real_axis):.3f} mm)")
        return line

    def to(frame: str) -> Pose | None:  # the truth's frame (main) into `frame`
        if not true or frame == true["frame"]:
            return Pose.identity() if true else None
        registered = (truth or {}).get("main_in_reference")
        return Pose(registered["R"], registered["t"]) if registered else None

    lines = [f"turntable axes (joint fit, {table['frames_used']} frames, RMS "
             f"{table['rms_px']:.3f} px), in {table['frame']}:"]
    lines += [axis_line(n, table[n], true and true[n], to(table["frame"]))
              for n in ("pan", "tilt")]
    for label, key in (("the same, in", "in_reference"), ("seed 001's pipeline, in", "seed_001")):
        if table["frame"] != table[key]["frame"] or key == "seed_001":
            lines.append(f"  {label} {table[key]['frame']}:")
            lines += ["  " + axis_line(n, table[key][n], true and true[n],
                                       to(table[key]["frame"])) for n in ("pan", "tilt")]
    lines.append(f"  tilt is {table['skew_deg']:.3f} deg from perpendicular to pan and misses it "
                 f"by {table['miss_distance_mm']:.3f} mm"
                 + (f" (true {true['skew_deg']:.3f} deg, {true['miss_distance_mm']:.3f} mm)"
                    if true else ""))
    errors = table["angle_errors"]
    parts = []
    for name in ("pan", "tilt"):
        values = np.array([e[f"{name}_error_deg"] for e in errors])
        worst = errors[int(np.argmax(np.abs(values)))]
        parts.append(f"{name} RMS {np.sqrt(np.mean(values**2)):.4f} deg, largest "
                     f"{worst[f'{name}_error_deg']:+.4f} deg at pan {worst['pan_deg']:g}, "
                     f"tilt {worst['tilt_deg']:g}")
    lines.append(f"  turntable angle error (measured from the images minus the reading, "
                 f"{len(errors)} shots): {'; '.join(parts)}; the readings' noise "
                 f"{table['reading_noise_deg']:.4f} deg"
                 + (f" (true {true['reading_noise_deg']:.4f} deg)" if true else ""))
    if table["frames_left_out"]:
        lines.append(f"  {len(table['frames_left_out'])} frame(s) left out as disagreeing "
                     "with the rest (see the warnings)")
    return lines


def _localization_summary(located: dict, truth: dict | None) -> list[str]:
    """Each position with its uncertainty (and its error, for the twin)."""
    import numpy as np

    true = (truth or {}).get("localization", {}).get("positions", {})
    lines = [f"positions in {located['frame']} ({located['turntable']} turntable):"]
    errors = []
    for name, p in located["positions"].items():
        line = (f"  {name}: [{', '.join(f'{v:.2f}' for v in p['xyz'])}] ± {p['std_mm']:.3f} mm, "
                f"{p['frames']} frame(s), RMS {p['rms_px']:.3f} px")
        if p.get("circle_bias_px"):
            line += (f", circle-centre bias up to {p['circle_bias_px']:.3f} px corrected "
                     f"({p['circle_bias_shift_mm']:.3f} mm)")
        if name in true:
            errors.append(float(np.linalg.norm(np.subtract(p["xyz"], true[name]["xyz"]))))
            line += f" (off the truth by {errors[-1]:.3f} mm)"
        lines.append(line)
    if errors:
        lines.append(f"  off the truth: mean {np.mean(errors):.3f} mm, largest "
                     f"{np.max(errors):.3f} mm")
    return lines


def _reference_summary(rows: list[dict]) -> list[str]:
    """Seed 001's Table 2: measured distances against the reference ones."""
    import numpy as np

    lines = ["against the reference distances (mm):",
             f"  {'from':<8} {'to':<8} {'reference':>10} {'measured':>10} {'error':>8} "
             f"{'± std':>7}"]
    lines += [f"  {r['from']:<8} {r['to']:<8} {r['reference_mm']:10.3f} {r['measured_mm']:10.3f}"
              f" {r['error_mm']:+8.3f} {r['std_mm']:7.3f}" for r in rows]
    lines.append(f"  mean absolute error {np.mean([abs(r['error_mm']) for r in rows]):.3f} mm")
    return lines


def _offset_summary(offset: dict, truth_file: dict | None) -> list[str]:
    """The offset results as lines, each method beside the others (and the truth)."""
    truth = (truth_file or {}).get("offset")

    def true(key, unit):
        return f" (true {truth[key]:.3f} {unit})" if truth else ""

    lines = [f"offset ({offset['method']} fit, {offset['frames_used']} frames, "
             f"{offset['sweep_deg'][0]:g} to {offset['sweep_deg'][1]:g} deg):"]
    std = offset.get("distance_std_mm")
    lines.append(f"  distance {offset['distance_mm']:.3f}"
                 + (f" ± {std:.3f}" if std is not None else "") + " mm"
                 + true("distance_mm", "mm"))
    lines.append(f"  azimuth {offset['azimuth_deg']:.2f}"
                 + (f" ± {offset['azimuth_std_deg']:.2f}" if "azimuth_std_deg" in offset
                    else "") + " deg" + true("azimuth_deg", "deg"))
    move = offset["move_camera_mm"]
    lines.append(f"  move the camera by x {move[0]:+.3f}, y {move[1]:+.3f}, z {move[2]:+.3f} mm "
                 "(its own axes) to put its optical centre on the axis")
    world = offset["move_world_mm"]
    lines.append(f"  seed 000's eq. 13: dY {world['dY']:.3f} mm, dZ {world['dZ']:.3f} mm")
    methods = offset["methods"]
    if "coordinate_transformation" in methods:
        lines.append(f"  coordinate transformation: "
                     f"{methods['coordinate_transformation']['distance_mm']:.3f} mm")
    closed = methods["closed_form"]
    lines.append(f"  closed form: {closed['mean_mm']:.3f} ± {closed['std_mm']:.3f} mm over "
                 f"{closed['pairs']} pairs" + ("" if closed["assumption_holds"]
                                               else " (its assumption does not hold)"))
    if "verification" in offset:
        check = offset["verification"]
        sx, sy, sz = check["std_mm"]
        lines.append(f"  check after the move, {check['frames']} frames: optical centres "
                     f"within x {sx:.3f}, y {sy:.3f}, z {sz:.3f} mm (one sigma, PnP)")
        if "distance_mm" in check:
            after = (truth_file or {}).get("offset_after_move")
            lines.append(f"  distance to the axis after the move: {check['distance_mm']:.3f} ± "
                         f"{check['distance_std_mm']:.3f} mm"
                         + (f" (true {after['distance_mm']:.3f} mm)" if after else ""))
    return lines


def _cmd_export(args, progress) -> dict:
    from core.calibration.document import load_calibration
    from core.formats.export import export_camera

    doc = load_calibration(args.calibration)
    names = list(doc.get("cameras", {}))
    camera = args.camera or ("main" if "main" in names else names[0] if len(names) == 1 else None)
    if camera is None:
        raise InputError(f"holds several cameras ({', '.join(names) or 'none'}): choose one "
                         "with --camera", args.calibration)
    export_camera(doc, camera, args.format, args.output, where=args.calibration)
    return {"output": args.output, "camera": camera, "format": args.format,
            "summary": [f"wrote {args.output} ({args.format}, camera {camera})"]}


def _cmd_report(args, progress) -> dict:
    """`rotvis report`: the calibration file as one self-contained HTML page."""
    from core.calibration.document import load_calibration
    from core.reporting.report import write_calibration_report

    doc = load_calibration(args.calibration)
    output = _checked_output(args.output
                             or str(Path(args.calibration).with_name("report.html")))
    comparison = None
    if args.reference:
        from core.procedures.localize import read_reference_distances, reference_comparison

        references = read_reference_distances(args.reference)
        located = doc.get("localization")
        positions = located.get("positions") if isinstance(located, dict) else None
        if not isinstance(positions, dict):
            raise InputError("holds no localized positions to compare with the reference "
                             "distances", args.calibration)
        try:
            comparison = reference_comparison(positions, references)
        except (KeyError, TypeError, ValueError):
            raise InputError("the localized positions lack their xyz or covariance_mm2",
                             args.calibration) from None
    write_calibration_report(output, doc, args.calibration, comparison)
    return {"output": str(output), "summary": [f"wrote {output}"]}


def _cmd_simulate(args, progress) -> dict:
    from core.twin.scenarios import SCENARIOS, simulate

    if args.list:
        return {"scenarios": {n: s.description for n, s in SCENARIOS.items()},
                "summary": [f"{n:12s} {s.description}" for n, s in SCENARIOS.items()]}
    if not args.scenario or not args.output:
        raise InputError("give a scenario and -o DIR (or --list)")
    from core.jobs import run_job
    from core.twin.rig import load_rig
    from core.twin.scenarios import SimulationOptions

    if args.noise < 0 or args.blur < 0:
        raise InputError("--noise and --blur must not be negative")
    if args.exposure <= 0 or not 0 <= args.vignetting < 1:
        raise InputError("--exposure must be positive and --vignetting from 0 to below 1")
    options = SimulationOptions(noise_std=args.noise, blur_sigma_px=args.blur,
                                exposure=args.exposure, vignetting=args.vignetting,
                                reading_noise_deg=args.reading_noise,
                                sweep_deg=_numbers(args.sweep, ":", 3, "--sweep"),
                                image_size=_numbers(args.image_size, "x", 2, "--image-size",
                                                    int),
                                workers=args.workers)
    rig = load_rig(args.rig) if args.rig else None
    written = run_job(simulate(args.scenario, args.output, args.seed, options, rig), progress)
    return {"output": str(written), "scenario": args.scenario, "seed": args.seed,
            "summary": [f"wrote {written}"]}


def _numbers(text: str | None, separator: str, count: int, option: str, kind=float):
    """'a:b:c' (or 'WxH') as a tuple of `count` numbers, or None when not given."""
    if text is None:
        return None
    try:
        values = tuple(kind(v) for v in text.split(separator))
    except ValueError:
        values = ()
    if len(values) != count:
        example = "START:STOP:STEP" if count == 3 else "WIDTHxHEIGHT"
        raise InputError(f"{option} {text!r}: expected {example}")
    return values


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
    if np.any(focal <= 0):
        raise InputError("--fx and --fy must be positive")
    if abs(args.angle) < 1e-9:
        raise InputError("--angle must not be zero: the closed form needs a turn")
    norm = [(data[:, k:k + 2] - centre) / focal for k in (0, 2, 4, 6)]
    per_pair = distance_from_pairs(norm[0], norm[1], norm[2], norm[3], data[:, 8], args.angle)
    summary = [f"pair {k + 1}: l = {v:.2f} mm" for k, v in enumerate(per_pair)]
    summary.append(f"mean: {per_pair.mean():.2f} mm over {len(per_pair)} pairs")
    return {"per_pair_mm": per_pair, "mean_mm": float(per_pair.mean()), "summary": summary}


def _read_csv(path: str, columns: tuple[str, ...]) -> list[list[float]]:
    """Rows of numbers under a header that has `columns` (any order, more allowed)."""
    import csv

    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            missing = [c for c in columns if c not in (reader.fieldnames or [])]
            if missing:
                raise InputError(f"the header lacks {', '.join(missing)}", path)
            rows = []
            for line, row in enumerate(reader, start=2):
                try:
                    rows.append([float(row[c]) for c in columns])
                except (TypeError, ValueError):
                    raise InputError("a value is not a number", f"{path}:{line}") from None
            return rows
    except FileNotFoundError:
        raise InputError("file not found", path) from None
    except UnicodeDecodeError:
        raise InputError("not a text (CSV) file", path) from None


def _cmd_plan_offset(args, progress) -> dict:
    import numpy as np

    from core.calibration.document import camera_model, load_calibration
    from core.geometry.camera import CameraModel
    from core.geometry.targets import Target
    from core.procedures.planning import plan_offset_sweep

    if args.calib:
        camera = camera_model(load_calibration(args.calib), args.camera, args.calib)
    else:
        width, height = _numbers(args.image_size, "x", 2, "--image-size", int)
        camera = CameraModel(np.array([[args.f, 0, (width - 1) / 2], [0, args.f,
                                                                       (height - 1) / 2],
                                       [0, 0, 1]]), np.zeros(5), (width, height))
    cols, rows = _numbers(args.board, "x", 2, "--board", int)
    board = Target.from_spec({"type": "chessboard", "grid": [cols, rows],
                              "spacing_mm": args.spacing_mm}, "--board")
    for name in ("distance_mm", "noise_px", "offset_mm", "accuracy_mm"):
        if getattr(args, name) <= 0:
            raise InputError(f"--{name.replace('_', '-')} must be positive")
    if args.reading_noise_deg < 0:
        raise InputError("--reading-noise-deg must be 0 or more")
    plan = plan_offset_sweep(camera, board, args.distance_mm, args.noise_px, args.accuracy_mm,
                             args.offset_mm, args.reading_noise_deg)
    if not plan.options:
        raise InputError(f"the board ({cols}x{rows} of {args.spacing_mm:g} mm at "
                         f"{args.distance_mm:g} mm) does not fit in the image")
    summary = [f"{'sweep':>14s} {'step':>6s} {'frames':>7s} {'distance std mm':>16s}"]
    for o in plan.options:
        mark = "  <- plan" if o == plan.chosen else ""
        summary.append(f"{-o.range_deg:+6.1f}..{o.range_deg:+5.1f} {o.step_deg:6.1f} "
                       f"{o.frames:7d} {o.distance_std_mm:16.4f}{mark}")
    if plan.chosen:
        c = plan.chosen
        summary.append(f"plan: turn from {-c.range_deg:g} to {c.range_deg:g} deg in steps of "
                       f"{c.step_deg:g} deg ({c.frames} frames): the distance to "
                       f"±{c.distance_std_mm:.4f} mm (one sigma), {args.accuracy_mm:g} wanted")
    else:
        best = min(plan.options, key=lambda o: o.distance_std_mm)
        summary.append(f"no sweep reaches ±{args.accuracy_mm:g} mm; the best, "
                       f"{-best.range_deg:g}..{best.range_deg:g} deg in {best.step_deg:g} deg "
                       f"steps, gives ±{best.distance_std_mm:.4f} mm: bring the board closer, "
                       "use a larger one or a longer lens")
    return {"options": [o.__dict__ for o in plan.options],
            "plan": plan.chosen.__dict__ if plan.chosen else None, "summary": summary}
