"""The procedures of a calibration, run in order on one image set (batch mode).

Each step takes the image set and the calibration so far, and returns the
sections it adds; `run_batch` chains them and the command line, the tests and the
desktop application all call the same functions. Steps, in order: intrinsics,
rig (with the registration), axes, offset, localize.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from core.calibration.document import (
    camera_model_spread,
    load_calibration,
    merge_calibration,
    new_calibration,
)
from core.detection.images import Detection, detect_files
from core.errors import InputError, TargetNotFound
from core.formats.imageset import ImageSet
from core.jobs import Job, Progress
from core.procedures.intrinsics import IntrinsicsOptions, IntrinsicsResult, calibrate_intrinsics

STEPS = ("intrinsics", "rig", "axes", "offset", "localize")
STEP_ROLES = {"intrinsics": ("intrinsics",), "rig": ("rig", "register"),
              "axes": ("axis-pan", "axis-tilt"), "offset": ("offset", "offset-verify"),
              "localize": ("localize",)}
RIG_REFERENCE = "aux1"
SMALL_SWEEP_STD_MM = 0.25  # a distance less certain than this cannot guide seed 000's 0.16 mm
CLOSED_FORM_PAIRS_REPORTED = 10  # seed 000 reports ten pairs


@dataclass
class StepReport:
    """What one step computed: its calibration sections and its warnings."""

    sections: dict
    warnings: list[str] = field(default_factory=list)
    intrinsics: dict[str, IntrinsicsResult] = field(default_factory=dict)
    detections: list[Detection] = field(default_factory=list)


@dataclass
class BatchReport:
    calibration: dict
    steps: dict[str, StepReport]
    notes: list[str] = field(default_factory=list)  # warnings about the set as a whole

    @property
    def warnings(self) -> list[str]:
        return self.notes + [w for report in self.steps.values() for w in report.warnings]


def supplied_calibration(imageset: ImageSet, calib_path: str | os.PathLike | None) -> dict:
    """Earlier results given with the set: its `calibration` file, the cameras' `intrinsics`
    files, then `calib_path` (the command line's --calib), later ones winning."""
    doc = new_calibration()
    if imageset.calibration:
        doc = merge_calibration(doc, load_calibration(imageset.path_of(imageset.calibration)))
    for name, entry in imageset.cameras.items():
        if entry.intrinsics:
            path = imageset.path_of(entry.intrinsics)
            cameras = load_calibration(path).get("cameras", {})
            if name in cameras:
                chosen = cameras[name]
            elif len(cameras) == 1:
                chosen = next(iter(cameras.values()))
            else:
                raise InputError(f"holds no camera named {name!r} (it has: "
                                 f"{', '.join(cameras) or 'none'})", str(path))
            doc = merge_calibration(doc, {"cameras": {name: chosen}})
    if calib_path:
        doc = merge_calibration(doc, load_calibration(calib_path))
    return doc


def intrinsics_step(imageset: ImageSet, options: IntrinsicsOptions = IntrinsicsOptions(),
                    cameras: list[str] | None = None, workers: int | None = None,
                    cache_folder: str | None = None) -> Job[StepReport]:
    """Calibrate every camera that has `intrinsics` frames (or those named in `cameras`)."""
    frames = imageset.frames_of("intrinsics")
    if cameras:
        for name in cameras:
            if name not in imageset.cameras:
                raise InputError(f"no camera {name!r} in the image set (it has: "
                                 f"{', '.join(imageset.cameras)})")
        frames = [f for f in frames if f.camera in cameras]
    if not frames:
        raise InputError("the image set has no intrinsics frames"
                         + (f" for {', '.join(cameras)}" if cameras else ""))
    tasks = [(str(imageset.path_of(f.image)), imageset.targets[f.target], f.image)
             for f in frames]
    detections = yield from detect_files(tasks, workers=workers, cache_folder=cache_folder,
                                         stage="detecting targets")
    report = StepReport(sections={"cameras": {}}, detections=detections)
    for d in detections:
        if not d.found:
            report.warnings.append(f"{_display_path(imageset.path_of(d.image))}: {d.reason}")
    for name in dict.fromkeys(f.camera for f in frames):
        pairs = [(d, imageset.targets[f.target])
                 for f, d in zip(frames, detections, strict=True) if f.camera == name]
        if not any(d.found for d, _ in pairs):
            targets = ", ".join(sorted({f"{f.target} ({_describe(imageset.targets[f.target])})"
                                        for f in frames if f.camera == name}))
            raise TargetNotFound(f"the target {targets} was found in none of its "
                                 f"{len(pairs)} images: check the target's type and grid",
                                 f"camera {name}")
        yield Progress(f"calibrating {name}", 0, 1, name)
        result = calibrate_intrinsics(pairs, options, camera_name=name)
        report.intrinsics[name] = result
        report.warnings.extend(result.warnings)
        report.warnings.extend(f"{image}: rejected as an outlier ({rms:.3f} px RMS)"
                               for image, rms in result.rejected_views.items())
        report.sections["cameras"][name] = result.to_section()
    return report


def run_batch(imageset: ImageSet, steps: list[str] | None = None,
              base: dict | None = None, intrinsics_options: IntrinsicsOptions = IntrinsicsOptions(),
              workers: int | None = None, cache_folder: str | None = None,
              cameras: list[str] | None = None) -> Job[BatchReport]:
    """Run every requested step that the set has frames for; returns the merged calibration.

    `cameras` limits the intrinsics step to the cameras named."""
    wanted = steps or [s for s in STEPS if _has_frames(imageset, s)]
    unknown = [s for s in wanted if s not in STEPS]
    if unknown:
        raise InputError(f"unknown step(s) {', '.join(unknown)} (this version runs: "
                         f"{', '.join(STEPS)})")
    if not wanted:
        raise InputError("the image set has no frames for any step this version runs "
                         f"({', '.join(STEPS)})")
    for step in wanted:
        if not _has_frames(imageset, step):
            raise InputError(f"the image set has no frames for the {step} step (roles "
                             f"{', '.join(STEP_ROLES[step])})")
    calibration = base if base is not None else new_calibration()
    if "simulated" in imageset.extra:  # never let simulated results pass for measured ones
        calibration = merge_calibration(calibration, {"simulated": imageset.extra["simulated"]})
    reports: dict[str, StepReport] = {}
    for step in [s for s in STEPS if s in wanted]:
        if step == "intrinsics":
            report = yield from intrinsics_step(imageset, intrinsics_options, cameras, workers,
                                                cache_folder)
        elif step == "rig":
            report = yield from rig_step(imageset, calibration, workers, cache_folder)
        elif step == "axes":
            report = yield from axes_step(imageset, calibration, workers, cache_folder)
        elif step == "offset":
            report = yield from offset_step(imageset, calibration, workers, cache_folder)
        else:
            report = yield from localize_step(imageset, calibration, workers, cache_folder)
        reports[step] = report
        calibration = merge_calibration(calibration, report.sections)
    handled = {role for roles in STEP_ROLES.values() for role in roles}
    roles_left = sorted({f.role for f in imageset.frames if f.role not in handled})
    notes = [f"frames of role(s) {', '.join(roles_left)} are not processed by this version"
             ] if roles_left else []
    return BatchReport(calibration=calibration, steps=reports, notes=notes)


def _intrinsics(calibration: dict, names) -> dict:
    """The camera models of `names`, or InputError naming the first without intrinsics."""
    from core.calibration.document import camera_model

    models = {}
    for name in sorted(names):
        try:
            models[name] = camera_model(calibration, name)
        except InputError:
            raise InputError(f"no intrinsics for camera {name}: give intrinsics frames or an "
                             "earlier calibration (--calib)") from None
    return models


def _detect_views(imageset: ImageSet, step: str, frames: list, make_view, stage: str,
                  workers: int | None, cache_folder: str | None):
    """Detect each frame's target; returns (report, {role: [make_view(frame, detection)]})
    with every role of `step`, the frames whose target is not found left out with a
    warning each."""
    tasks = [(str(imageset.path_of(f.image)), imageset.targets[f.target], f.image)
             for f in frames]
    detections = yield from detect_files(tasks, workers=workers, cache_folder=cache_folder,
                                         stage=stage)
    report = StepReport(sections={}, detections=detections)
    views: dict[str, list] = {role: [] for role in STEP_ROLES[step]}
    for frame, found in zip(frames, detections, strict=True):
        if found.found:
            views[frame.role].append(make_view(frame, found))
        else:
            report.warnings.append(f"{_display_path(imageset.path_of(found.image))}: "
                                   f"{found.reason}; frame left out")
    return report, views


def rig_step(imageset: ImageSet, calibration: dict, workers: int | None = None,
             cache_folder: str | None = None) -> Job[StepReport]:
    """The auxiliary cameras' poses in aux1 from `rig` shots (chained, then refined
    jointly), and the main camera's from `register` shots when the set has them."""
    from core.geometry.kinematics import Pose
    from core.procedures.rig import BoardView, fit_rig, register

    frames = [f for f in imageset.frames if f.role in STEP_ROLES["rig"]]
    for index, frame in enumerate(imageset.frames):
        if frame.role in ("rig", "register") and frame.shot is None:
            raise InputError(f"a {frame.role} frame needs its shot number: {frame.image}",
                             f"frames[{index}]")
    models = _intrinsics(calibration, {f.camera for f in frames})
    spreads = {name: camera_model_spread(calibration, name) for name in models}
    report, views = yield from _detect_views(
        imageset, "rig", frames, lambda frame, found: (frame.target, BoardView(
            frame.shot, frame.camera, frame.image, found.ids, found.points_px)),
        "detecting the rig's boards", workers, cache_folder)
    yield Progress("fitting the rig", 0, 1)
    sections: dict = {"cameras": {}}
    poses = {RIG_REFERENCE: Pose.identity()}
    if views["rig"]:
        target = _one_target(imageset, [t for t, _ in views["rig"]], "rig")
        rig = fit_rig([v for _, v in views["rig"]], models, target, RIG_REFERENCE, spreads)
        sections["rig_reference"] = RIG_REFERENCE
        sections["rig"] = {"rms_px": rig.rms_px, "shots": rig.shots,
                           "chained": {c: p.to_spec() for c, p in rig.chained.items()}}
        for name, placed in rig.cameras.items():
            sections["cameras"][name] = {"pose_in_reference": placed.section()}
            poses[name] = placed.pose
    else:
        poses.update({name: c.pose for name, c in _placed_cameras(calibration).items()})
    if views["register"]:
        target = _one_target(imageset, [t for t, _ in views["register"]], "register")
        main = register([v for _, v in views["register"]], models, target, poses,
                        spreads=spreads)
        sections["main_in_reference"] = {**main.section(),
                                         "shots": len({v.shot for _, v in views["register"]})}
    report.sections = sections
    yield Progress("fitting the rig", 1, 1)
    return report


def axes_step(imageset: ImageSet, calibration: dict, workers: int | None = None,
              cache_folder: str | None = None) -> Job[StepReport]:
    """The pan and tilt axes from the auxiliary cameras' `axis-pan` and `axis-tilt` frames:
    the joint fit (the result) and seed 001's pipeline beside it, in aux1 and, when the
    main camera is registered, in its frame at pan = tilt = 0."""
    from core.geometry.kinematics import Pose
    from core.procedures.axes import AxisView, carried_into, joint_axes, paper_axes, sweep_rms_mm
    from core.procedures.axes_checks import consistent_corner_order

    frames = [f for f in imageset.frames if f.role in STEP_ROLES["axes"]]
    for index, frame in enumerate(imageset.frames):
        if frame.role in ("axis-pan", "axis-tilt") and (
                frame.pan_deg is None or frame.tilt_deg is None or frame.shot is None):
            raise InputError(f"an axis frame needs pan_deg, tilt_deg and its shot: "
                             f"{frame.image}", f"frames[{index}]")
    models = _intrinsics(calibration, {f.camera for f in frames})
    placed = _placed_cameras(calibration)
    for name in models:
        if name != RIG_REFERENCE and name not in placed:
            raise InputError(f"camera {name} has no pose in {RIG_REFERENCE}: give rig shots "
                             "or an earlier calibration (--calib)")
    rig = {RIG_REFERENCE: Pose.identity(), **{n: c.pose for n, c in placed.items()}}
    target = _one_target(imageset, [f.target for f in frames], "axis")
    report, views = yield from _detect_views(
        imageset, "axes", frames, lambda frame, found: AxisView(
            frame.camera, frame.image, frame.shot, frame.pan_deg, frame.tilt_deg, found.ids,
            found.points_px), "detecting the turntable's board", workers, cache_folder)
    yield Progress("fitting the axes", 0, 1)
    ordered, renumbered = consistent_corner_order(views["axis-pan"] + views["axis-tilt"],
                                                  models, rig, target)
    report.warnings.extend(f"{image}: the board's corners were numbered from the other end "
                           "than in the rest of the sweep; renumbered" for image in renumbered)
    pan_count = len(views["axis-pan"])  # the order is kept: pan views first
    sweeps = {"pan": ordered[:pan_count], "tilt": ordered[pan_count:]}
    paper = paper_axes(sweeps["pan"], sweeps["tilt"], models, rig, target)
    joint = joint_axes(ordered, models, rig, target, paper,
                       {n: c.covariance for n, c in placed.items()},
                       {name: camera_model_spread(calibration, name) for name in models})
    report.warnings.extend(f"{image}: disagrees with the other frames ({rms:.3f} px RMS "
                           f"against {np.median(joint.view_rms):.3f} px for most); left out"
                           for image, rms in joint.disagreeing_views.items())
    fitted = [v for v in ordered if v.image not in joint.disagreeing_views]

    def section_of(estimate, stds=(None, None)) -> dict:
        out = {}
        for name, axis, std in (("pan", estimate.pan, stds[0]), ("tilt", estimate.tilt,
                                                                 stds[1])):
            sweep = [v for v in sweeps[name] if v.image not in joint.disagreeing_views]
            out[name] = {**axis.to_spec(),
                         "rms_mm": sweep_rms_mm(sweep, models, rig, target, axis)}
            if std is not None:
                out[name].update(direction_std_deg=std[0], point_std_mm=std[1])
        return out

    centre = joint.board_in_reference.apply(target.object_points().mean(axis=0)[None])[0]
    in_reference = {"frame": RIG_REFERENCE, **section_of(joint, (joint.pan_std,
                                                                 joint.tilt_std)),
                    "board_centre_at_zero_mm": centre}
    section = dict(in_reference)
    if "main_in_reference" in calibration:  # the registration's uncertainty adds to theirs
        from core.procedures.rig import CameraPose

        main = CameraPose.from_section(calibration["main_in_reference"])
        section = {"frame": "main",
                   "board_centre_at_zero_mm": main.pose.inverse().apply(centre[None])[0]}
        for name, axis, std in (("pan", joint.pan, joint.pan_std),
                                ("tilt", joint.tilt, joint.tilt_std)):
            moved, widened = carried_into(axis, std, main.pose, main.covariance)
            section[name] = {**moved.to_spec(), "rms_mm": in_reference[name]["rms_mm"],
                             "direction_std_deg": widened[0], "point_std_mm": widened[1]}
    reading_errors = [
        {"shot": v.shot, "pan_deg": v.pan_deg, "tilt_deg": v.tilt_deg,
         "pan_error_deg": e.pan_deg, "tilt_error_deg": e.tilt_deg,
         "pan_error_std_deg": e.pan_std_deg, "tilt_error_std_deg": e.tilt_std_deg}
        for v, e in ((_first_view_of(fitted, shot), e)
                     for shot, e in joint.reading_errors.items())]
    section.update({
        "method": "joint", "rms_px": joint.rms_px, "skew_deg": joint.skew_deg,
        "miss_distance_mm": joint.miss_mm, "reading_noise_deg": joint.reading_noise_deg,
        "angle_errors": reading_errors,
        "calibrated_range_deg": _calibrated_ranges(sweeps),
        "frame_rms_px": {v.image: float(r) for v, r in zip(fitted, joint.view_rms,
                                                            strict=True)},
        "frames_left_out": dict(joint.disagreeing_views),
        "in_reference": in_reference,
        "seed_001": {"frame": RIG_REFERENCE, **section_of(paper)},
        "frames_used": len(fitted)})
    report.sections["turntable"] = section
    yield Progress("fitting the axes", 1, 1)
    return report


ALL_ROUND_DEG = 330.0  # a sweep this wide calibrates every angle of its axis


def _calibrated_ranges(sweeps: dict) -> dict:
    """The readings each axis was calibrated over, (min, max) deg; an axis swept all
    round is left out (every reading of it is inside)."""
    from core.procedures.axes_checks import sweep_coverage_deg

    out = {}
    for name, views in sweeps.items():
        readings = [getattr(v, f"{name}_deg") for v in views]
        if sweep_coverage_deg(readings) < ALL_ROUND_DEG:
            out[name] = [min(readings), max(readings)]
    return out


def _first_view_of(views: list, shot: int):
    return next(v for v in views if v.shot == shot)


def _placed_cameras(calibration: dict) -> dict:
    """The auxiliary cameras' poses in the reference (`CameraPose`) that `calibration`
    holds, the reference's own left out."""
    from core.procedures.rig import CameraPose

    return {name: CameraPose.from_section(entry["pose_in_reference"])
            for name, entry in calibration.get("cameras", {}).items()
            if "pose_in_reference" in entry and name not in (RIG_REFERENCE, "main")}


def _one_target(imageset: ImageSet, names: list[str], role: str):
    if len(set(names)) > 1:
        raise InputError(f"{role} frames show several targets ({', '.join(sorted(set(names)))})"
                         ": one board per role")
    return imageset.targets[names[0]]


def offset_step(imageset: ImageSet, calibration: dict, workers: int | None = None,
                cache_folder: str | None = None) -> Job[StepReport]:
    """Seed 000's procedure: the distance of the optical centre from the pan axis, its
    direction and the move, by the joint fit (the result), the coordinate-transformation
    method and the closed form (beside it); the check of `offset-verify` frames."""
    from core.procedures.offset import (
        OffsetView,
        coordinate_transformation,
        joint_fit,
        verification,
    )
    from core.procedures.offset_closed_form import closed_form_on_frames

    frames = [f for f in imageset.frames if f.role in STEP_ROLES["offset"]]
    if not frames:
        raise InputError("the image set has no offset frames")
    for index, frame in enumerate(imageset.frames):
        if frame.role in ("offset", "offset-verify") and frame.pan_deg is None:
            raise InputError(f"an offset frame needs the turntable's reading (pan_deg): "
                             f"{frame.image}", f"frames[{index}]")
    names = sorted({f.camera for f in frames})
    if len(names) > 1:
        raise InputError(f"offset frames come from several cameras ({', '.join(names)}): "
                         "the procedure is for one camera")
    targets = {f.target for f in frames}
    if len(targets) > 1:
        raise InputError(f"offset frames show several targets ({', '.join(sorted(targets))}):"
                         " the board must stay the same")
    camera = _intrinsics(calibration, names)[names[0]]
    target = imageset.targets[targets.pop()]
    report, views = yield from _detect_views(
        imageset, "offset", frames, lambda frame, found: OffsetView(frame.image, frame.pan_deg,
                                                         found.ids, found.points_px),
        "detecting the offset board", workers, cache_folder)
    sweep = views["offset"]
    yield Progress("fitting the axis", 0, 1)
    transform = coordinate_transformation(camera, target, sweep)
    if len(sweep) >= 3:
        chosen = joint_fit(camera, target, sweep, start=transform)
        noise_px = chosen.rms_px / np.sqrt(2)
    else:
        chosen, noise_px = transform, 0.3
        report.warnings.append("two frames only: the joint fit needs three or more; the "
                               "result is the coordinate-transformation method's, without "
                               "an uncertainty")
    section = chosen.section()
    section["method"] = chosen.method
    section["methods"] = {"joint": chosen.section()} if chosen is not transform else {}
    section["methods"]["coordinate_transformation"] = transform.section()
    first = min(sweep, key=lambda v: abs(v.reading_deg))
    last = max(sweep, key=lambda v: abs(v.reading_deg - first.reading_deg))
    closed = closed_form_on_frames(camera, target.object_points(), first.ids, first.points_px,
                                   last.ids, last.points_px,
                                   last.reading_deg - first.reading_deg, noise_px)
    section["per_pair_mm"] = closed.per_pair_mm[:CLOSED_FORM_PAIRS_REPORTED]
    section["methods"]["closed_form"] = {
        "mean_mm": closed.mean_mm, "median_mm": closed.median_mm, "std_mm": closed.std_mm,
        "pairs": int(closed.per_pair_mm.size),
        "frames": [first.image, last.image], "theta_deg": closed.theta_deg,
        "model_residual_px": closed.model_residual_px,
        "assumption_holds": closed.assumption_holds}
    if not closed.assumption_holds:
        report.warnings.append(
            "the closed form's assumption (the offset along the optical axis, the axis "
            "parallel to the camera's y axis) does not hold here: its model misses the "
            f"second view by {closed.model_residual_px:.2f} px, and its "
            f"{closed.mean_mm:.2f} mm is biased; the result is the {chosen.method} fit's")
    if chosen.rms_px is not None:
        section["residuals"] = {"rms_px": chosen.rms_px,
                                "per_frame_rms_px": chosen.per_view_rms_px}
    section["frames_used"] = len(sweep)
    readings = [v.reading_deg for v in sweep]
    section["sweep_deg"] = [min(readings), max(readings)]
    if chosen.distance_std_mm is not None and chosen.distance_std_mm > SMALL_SWEEP_STD_MM:
        report.warnings.append(_small_sweep(camera, target, sweep, chosen, noise_px))
    if views["offset-verify"]:
        section["verification"] = verification(camera, target, views["offset-verify"],
                                               chosen.axis.direction)
    report.sections["offset"] = section
    yield Progress("fitting the axis", 1, 1)
    return report


def localize_step(imageset: ImageSet, calibration: dict, workers: int | None = None,
                  cache_folder: str | None = None) -> Job[StepReport]:
    """Seed 001's omnidirectional localization: every `position` of the `localize` frames
    in the main camera's frame at pan = tilt = 0, through the calibrated axes."""
    from core.procedures.localize import LocalizeView, locate, turntable_from_calibration

    frames = [f for f in imageset.frames if f.role in STEP_ROLES["localize"]]
    table = turntable_from_calibration(calibration)
    for index, frame in enumerate(imageset.frames):
        if frame.role != "localize":
            continue
        if frame.position is None or frame.pan_deg is None:
            raise InputError(f"a localize frame needs its position and pan_deg: {frame.image}",
                             f"frames[{index}]")
        if table.tilt is not None and frame.tilt_deg is None:
            raise InputError(f"a localize frame needs tilt_deg on a two-axis turntable: "
                             f"{frame.image}", f"frames[{index}]")
        if table.tilt is None and frame.tilt_deg:
            raise InputError(f"the calibration has the pan axis only, but the frame was "
                             f"taken at tilt {frame.tilt_deg:g} deg: {frame.image}",
                             f"frames[{index}]")
    names = sorted({f.camera for f in frames})
    if len(names) > 1:
        raise InputError(f"localize frames come from several cameras ({', '.join(names)}): "
                         "only the camera on the turntable locates")
    camera = _intrinsics(calibration, names)[names[0]]
    spread = camera_model_spread(calibration, names[0])
    report, views = yield from _detect_views(
        imageset, "localize", frames, lambda frame, found: (frame.target, LocalizeView(
            frame.image, frame.position, frame.pan_deg, frame.tilt_deg or 0.0, found.ids,
            found.points_px)), "detecting the targets", workers, cache_folder)
    for frame in frames:
        for axis in ("pan", "tilt"):
            low, high = table.ranges_deg.get(axis, (-np.inf, np.inf))
            reading = getattr(frame, f"{axis}_deg") or 0.0
            if not low - 1e-9 <= reading <= high + 1e-9:
                report.warnings.append(f"{frame.image}: {axis} {reading:g} deg is outside the "
                                       f"range the axes were calibrated over ({low:g} to "
                                       f"{high:g} deg)")
    positions = list(dict.fromkeys(f.position for f in frames))
    located = {}
    for k, name in enumerate(positions):
        yield Progress("locating", k, len(positions), name)
        mine = [v for _, v in views["localize"] if v.position == name]
        if not mine:
            count = sum(f.position == name for f in frames)
            report.warnings.append(f"position {name}: the target was found in none of its "
                                   f"{count} frame(s); not located")
            continue
        target = _one_target(imageset, [t for t, v in views["localize"] if v.position == name],
                             f"position {name}'s")
        located[name] = locate(name, mine, camera, target, table, spread).section()
    yield Progress("locating", len(positions), len(positions))
    if not located:
        raise TargetNotFound("the target was found in no localize frame")
    report.sections["localization"] = {
        "frame": "main", "turntable": "two-axis" if table.tilt is not None else "pan only",
        "positions": located}
    return report


def _small_sweep(camera, target, sweep, estimate, noise_px: float) -> str:
    """What a sweep too small gives, and what three times its range would (the bound on
    this geometry, as measured, with the same step and the readings' noise)."""
    from core.geometry.pnp import board_pose
    from core.procedures.offset import cramer_rao_distance_std

    readings = np.array(sorted(v.reading_deg for v in sweep))
    step = float(np.min(np.diff(readings)))
    centre, half = readings.mean(), 1.5 * np.ptp(readings)
    wider = np.arange(centre - half, centre + half + step / 2, step)
    nearest = min(sweep, key=lambda v: abs(v.reading_deg))
    board0 = board_pose(camera, target, nearest.ids, nearest.points_px).then(
        estimate.axis.motion(nearest.reading_deg))
    better = cramer_rao_distance_std(camera, target, estimate.axis, board0, wider, noise_px,
                                     estimate.reading_noise_deg or 0.0)
    return (f"the sweep covers only {readings[0]:g} to {readings[-1]:g} deg: the distance is "
            f"uncertain to ±{estimate.distance_std_mm:.2f} mm; {wider[0]:g} to {wider[-1]:g} "
            f"deg in steps of {step:g} would give ±{better:.3f} mm if the board stays in view "
            "(rotvis plan offset)")


def _has_frames(imageset: ImageSet, step: str) -> bool:
    return any(imageset.frames_of(role) for role in STEP_ROLES[step])


def _describe(target) -> str:
    return f"{target.kind} {target.grid[0]}x{target.grid[1]}"


def _display_path(path: Path) -> str:
    try:
        return os.path.relpath(path)
    except ValueError:
        return str(path)
