"""The axes step: the turntable's pan and tilt axes from the auxiliary cameras'
`axis-pan` and `axis-tilt` frames (`core.procedures.axes`): the joint fit (the result)
and seed 001's pipeline beside it, in the reference camera and, when the main camera is
registered, in its frame at pan = tilt = 0."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from core.calibration.document import Calibration
from core.calibration.rig import DEFAULT_REFERENCE
from core.calibration.turntable import (
    AXES,
    AngleError,
    AxesInFrame,
    AxisEstimate,
    TurntableSection,
)
from core.errors import InputError
from core.geometry.kinematics import Axis, Pose
from core.jobs import DETECTING, FITTING, Job, Progress, share
from core.messages import say
from core.pipeline.context import StepContext, StepInputs
from core.pipeline.frames import detect_frames, one_target, readings_checked
from core.pipeline.step import StepResult
from core.pipeline.summary import (
    Figure,
    Point,
    Series,
    Summary,
    Table,
    method_label,
    number,
    vector,
)
from core.procedures.checkpoints import fit_job
from core.procedures.noise import NOISE_ROUNDS
from core.twin.truth import Truth

ROLES = ("axis-pan", "axis-tilt")
AXIS_WORDS = {"pan": say("pan"), "tilt": say("tilt")}  # the axes' names, to translate
ALL_ROUND_DEG = 330.0  # a sweep this wide calibrates every angle of its axis


def run(context: StepContext, inputs: StepInputs) -> Job[StepResult]:
    """Both axes from the board on the turntable seen by the auxiliary cameras, whose
    poses come from the rig (the reference camera's own at the identity)."""
    from core.procedures.axes import AxisView, carried_into, joint_axes, paper_axes
    from core.procedures.axes_checks import consistent_corner_order

    imageset, options = context.imageset, context.options
    frames = [f for f in imageset.frames if f.role in ROLES]
    for index, frame in enumerate(imageset.frames):
        if frame.role in ROLES and (frame.pan_deg is None or frame.tilt_deg is None
                                    or frame.shot is None):
            raise InputError(say("an axis frame needs pan_deg, tilt_deg and its shot: {image}",
                                 image=frame.image), f"frames[{index}]")
    cameras = {name: inputs.camera(name) for name in sorted({f.camera for f in frames})}
    models = {name: c.model for name, c in cameras.items()}
    reference = DEFAULT_REFERENCE
    others = [name for name in models if name != reference]
    rig = inputs.optional("rig") if others else None
    placed = {} if rig is None else dict(rig.cameras)
    for name in others:
        if name not in placed:
            raise InputError(say("camera {camera} has no pose in {reference}: give rig shots or "
                                 "an earlier calibration (--calib)", camera=name,
                                 reference=reference))
    poses = {reference: Pose.identity(), **{n: placed[n].pose for n in others}}
    target = one_target(imageset, [f.target for f in frames], "axis")
    detected = yield from share(detect_frames(
        imageset, frames, "detecting the turntable's board", options.workers,
        options.cache_folder, cameras=models), *DETECTING)
    kept, contradicted = readings_checked(imageset, detected.found, models,
                                          {"axis-pan": "pan", "axis-tilt": "tilt"})
    detected = replace(detected, found=kept)
    result = StepResult(sections=[], warnings=list(detected.warnings) + contradicted,
                        detections=detected.detections)
    yield Progress("fitting the axes", 0, 1, span=FITTING)
    views = {role: [AxisView(f.camera, f.image, f.shot, f.pan_deg, f.tilt_deg, d.ids,
                             d.points_px) for f, d in detected.of_role(role)]
             for role in ROLES}
    ordered, renumbered = consistent_corner_order(views["axis-pan"] + views["axis-tilt"],
                                                  models, poses, target)
    result.warnings.extend(f"{image}: the board's corners were numbered from the other end "
                           "than in the rest of the sweep; renumbered" for image in renumbered)
    pan_count = len(views["axis-pan"])  # the order is kept: pan views first
    sweeps = {"pan": ordered[:pan_count], "tilt": ordered[pan_count:]}
    paper = paper_axes(sweeps["pan"], sweeps["tilt"], models, poses, target)
    joint = yield from share(fit_job("fitting the axes", joint_axes, ordered, models, poses, target,
                                     paper, {n: placed[n].covariance for n in others
                                            if placed[n].covariance is not None},
                                     {name: c.spread() for name, c in cameras.items()},
                                     noise_rounds=NOISE_ROUNDS if options.sequential else 1),
                             *FITTING)  # without --sequential the joint adjustment follows
    left_out = joint.disagreeing_views
    result.warnings.extend(f"{image}: disagrees with the other frames ({rms:.3f} px RMS "
                           f"against {np.median(joint.view_rms):.3f} px for most); left out"
                           for image, rms in left_out.items())
    fitted = [v for v in ordered if v.image not in left_out]
    found = {d.image: (f, d) for f, d in detected.found}
    result.used = [(found[v.image][0], replace(found[v.image][1], ids=v.ids,
                                                points_px=v.points_px)) for v in fitted]
    circles = {name: [v for v in sweeps[name] if v.image not in left_out] for name in AXES}
    in_reference = _axes_in(reference, joint, circles, models, poses, target)
    centre = joint.board_in_reference.apply(target.object_points().mean(axis=0)[None])[0]
    in_reference = replace(in_reference, board_centre_at_zero_mm=centre)
    result_axes = in_reference
    registration = inputs.optional("registration")
    if registration is not None:  # the registration's uncertainty adds to theirs
        main = registration.main
        carried = {}
        for name in AXES:
            estimate = getattr(in_reference, name)
            moved, (direction_std, point_std) = carried_into(
                estimate.axis, (estimate.direction_std_deg, estimate.point_std_mm), main.pose,
                main.covariance)
            carried[name] = AxisEstimate(moved, direction_std, point_std,
                                         estimate.circles_rms_mm)
        result_axes = AxesInFrame("main", carried["pan"], carried["tilt"],
                                  main.pose.inverse().apply(centre[None])[0])
    shots = {v.shot: v for v in reversed(fitted)}  # each shot's first view
    result.sections.append(TurntableSection(
        axes=result_axes, in_reference=in_reference,
        seed_001=_axes_in(reference, paper, circles, models, poses, target, stds=False),
        method="joint", rms_px=joint.rms_px, skew_deg=joint.skew_deg,
        miss_distance_mm=joint.miss_mm, reading_noise_deg=joint.reading_noise_deg,
        angle_errors=tuple(
            AngleError(shot, shots[shot].pan_deg, shots[shot].tilt_deg, e.pan_deg, e.tilt_deg,
                       e.pan_std_deg, e.tilt_std_deg)
            for shot, e in joint.reading_errors.items()),
        calibrated_range_deg=_calibrated_ranges(sweeps),
        frame_rms_px={v.image: float(r) for v, r in zip(fitted, joint.view_rms, strict=True)},
        frames_left_out=dict(left_out), frames_used=len(fitted), **context.stamp(inputs)))
    yield Progress("fitting the axes", 1, 1, span=FITTING)
    return result


def _axes_in(frame: str, estimate, sweeps: dict, models, poses, target,
             stds: bool = True) -> AxesInFrame:
    """An estimate's axes as a section keeps them, each with how far its sweep's board
    points lie from circles about it."""
    from core.procedures.axes import sweep_rms_mm

    out = {}
    for name in AXES:
        axis = getattr(estimate, name)
        std = getattr(estimate, f"{name}_std") if stds else None
        out[name] = AxisEstimate(axis, *(std if std is not None else (None, None)),
                                 sweep_rms_mm(sweeps[name], models, poses, target, axis))
    return AxesInFrame(frame, out["pan"], out["tilt"])


def _calibrated_ranges(sweeps: dict) -> dict[str, tuple[float, float]]:
    """The readings each axis was calibrated over, (min, max) deg; an axis swept all
    round is left out (every reading of it is inside)."""
    from core.procedures.axes_checks import sweep_coverage_deg

    out = {}
    for name, views in sweeps.items():
        readings = [getattr(v, f"{name}_deg") for v in views]
        if sweep_coverage_deg(readings) < ALL_ROUND_DEG:
            out[name] = (min(readings), max(readings))
    return out


# --- the summary ---------------------------------------------------------------------------

def summarize(calibration: Calibration, truth: Truth | None) -> list[Summary]:
    """The axes with their one-sigma, in the result's frame, in the reference and by seed
    001's pipeline; skew, miss, the readings' noise and angle errors; the frames' RMS."""
    table = calibration.turntable
    if table is None:
        return []
    true = truth.calibration if truth else None
    to_frame = _truth_into(true)
    figures: list[Figure] = []
    axes_rows = []
    for label, key, axes in (("result, in", "turntable", table.axes),
                             ("the same, in", "turntable.in_reference", table.in_reference),
                             ("the circle fits, in", "turntable.seed_001", table.seed_001)):
        if axes is None or (key == "turntable.in_reference" and axes.frame == table.frame):
            continue
        for name in AXES:
            estimate = getattr(axes, name)
            if estimate is None:
                continue
            real = to_frame(axes.frame, name)
            axis_label = (say("{axis} axis in {frame} (circle fits)", axis=AXIS_WORDS[name],
                              frame=axes.frame) if key == "turntable.seed_001"
                          else say("{axis} axis in {frame}", axis=AXIS_WORDS[name],
                                   frame=axes.frame))
            figures += _axis_figures(f"{key}.{name}", axis_label, estimate, real)
            axes_rows.append((f"{label} {axes.frame}", name,
                              vector(estimate.axis.direction, 6),
                              _std_text(estimate.direction_std_deg, "°", 4),
                              f"{vector(estimate.axis.point_mm, 3)} mm",
                              _std_text(estimate.point_std_mm, "mm", 3),
                              "" if estimate.circles_rms_mm is None
                              else f"{number(estimate.circles_rms_mm, 4)} mm"))
    real_table = true.turntable if true is not None else None
    for key, label, value, std, unit, decimals, true_value in (
            ("skew", say("tilt from perpendicular to pan"), table.skew_deg,
             table.skew_std_deg, "°", 3, real_table.skew_deg if real_table else None),
            ("miss", say("tilt misses pan by"), table.miss_distance_mm,
             table.miss_distance_std_mm, "mm", 3,
             real_table.miss_distance_mm if real_table else None),
            ("reading_noise", say("the readings' noise (1σ)"), table.reading_noise_deg, None,
             "°", 4,
             real_table.reading_noise_deg if real_table else None)):
        if value is not None:
            figures.append(Figure(f"turntable.{key}", label, value, unit, std, decimals,
                                  truth=None if true_value is None else
                                  f"true {number(true_value, decimals)}"
                                  + ("°" if unit == "°" else f" {unit}")))
    notes, series = [], []
    for name in AXES:
        rms = table.angle_error_rms_deg(name)
        if rms is None:
            continue
        worst = table.largest_angle_error(name)
        figures.append(Figure(f"turntable.{name}_angle_error_rms",
                              say("{axis} angle error over its sweep (RMS)",
                                  axis=AXIS_WORDS[name]), rms,
                              "°", decimals=4))
        other = "tilt" if name == "pan" else "pan"
        notes.append(say("{axis} angle error (measured from the images minus the reading, "
                         "over the {axis} sweep at {other} 0, {shots} shots): RMS {rms}°, "
                         "largest {largest}° at {axis} {reading}°", axis=AXIS_WORDS[name],
                         other=AXIS_WORDS[other], shots=len(table.angle_error_curve(name)),
                         rms=number(rms, 4),
                         largest=number(worst.error(name)[0], 4, sign=True),
                         reading=number(worst.reading(name))))
        series.append(Series(
            f"turntable.{name}_angle_error", f"The {name} angle error over the {name} sweep "
            f"(at {other} 0), measured from the images minus the reading, ± 1σ", "curve",
            f"{name} reading (°)", "error (°)",
            tuple(Point(e.reading(name), e.error(name)[0], e.error(name)[1], f"shot {e.shot}")
                  for e in table.angle_error_curve(name))))
    for name in AXES:  # a fitted axis without a range was swept all round
        span = table.calibrated_range_deg.get(name)
        if span is not None or table.method is not None:
            notes.append(say("{axis} readings calibrated: {start} to {end}°",
                             axis=AXIS_WORDS[name], start=number(span[0]), end=number(span[1]))
                         if span else say("{axis} readings calibrated: all round",
                                          axis=AXIS_WORDS[name]))
    comparable = table.in_reference or table.axes
    if table.seed_001 is not None and comparable.frame == table.seed_001.frame:
        from core.procedures.axes import direction_error_deg, position_error_mm

        for name in AXES:
            ours, theirs = getattr(comparable, name), getattr(table.seed_001, name)
            if ours is not None and theirs is not None:
                notes.append(say("the circle fits' {axis} axis is {angle}° and {distance} mm "
                                 "from the {method}'s", axis=AXIS_WORDS[name],
                                 angle=number(direction_error_deg(theirs.axis, ours.axis), 4),
                                 distance=number(position_error_mm(theirs.axis, ours.axis), 3),
                                 method=method_label(table.method)))
    if table.frames_left_out:
        notes.append(say("{count} frame(s) left out as disagreeing with the rest",
                         count=len(table.frames_left_out)))
    frames = sorted([(image, rms, False) for image, rms in table.frame_rms_px.items()]
                    + [(image, rms, True) for image, rms in table.frames_left_out.items()])
    if frames:
        series.append(Series("turntable.frame_rms", "Per-frame RMS reprojection error of the "
                             "axes fit", "bars", "frame", "RMS (px)",
                             tuple(Point(None, rms, None, image, bad)
                                   for image, rms, bad in frames),
                             "left out: disagrees with the other frames"))
    angle_rows = tuple(
        (str(e.shot), f"{number(e.pan_deg)}°", f"{number(e.tilt_deg)}°",
         Figure("", "", e.pan_error_deg, "°", e.pan_error_std_deg, 4).text,
         Figure("", "", e.tilt_error_deg, "°", e.tilt_error_std_deg, 4).text)
        for e in table.angle_errors)
    tables = [Table("turntable.axes", "axis lines: unit direction and the foot of the "
                    "perpendicular from the frame's origin; tilt at pan = 0",
                    ("", "axis", "direction", "± 1σ", "point", "± 1σ", "off its circles (RMS)"),
                    tuple(axes_rows), detail=True)]
    if angle_rows:
        tables.append(Table("turntable.angle_errors", "the turntable's angle error per shot",
                            ("shot", "pan reading", "tilt reading", "pan error ± 1σ",
                             "tilt error ± 1σ"), angle_rows, detail=True))
    method = method_label(table.method)
    title = (say("turntable axes ({method}, {frames} frames, RMS {rms} px), in {frame}",
                 method=method, frames=table.frames_used, rms=number(table.rms_px, 3),
                 frame=table.frame)
             if table.frames_used is not None and table.rms_px is not None else
             say("turntable axes ({method}), in {frame}", method=method, frame=table.frame))
    return [Summary("turntable", title, table, tuple(figures), tuple(notes), tuple(tables),
                    tuple(series))]


def _std_text(std: float | None, unit: str, decimals: int) -> str:
    return "" if std is None else "± " + Figure("", "", std, unit, decimals=decimals).text


def _axis_figures(key: str, label: str, estimate: AxisEstimate, real: Axis | None
                  ) -> list[Figure]:
    from core.procedures.axes import direction_error_deg, position_error_mm

    direction_truth = position_truth = None
    if real is not None:
        direction_truth = say("off the truth by {angle}°", angle=number(
            direction_error_deg(estimate.axis, real), 4))
        position_truth = say("off the truth by {distance} mm", distance=number(
            position_error_mm(estimate.axis, real), 3))
    out = [Figure(f"{key}.direction", say("{axis}: direction", axis=label),
                  tuple(estimate.axis.direction), "", decimals=5, truth=direction_truth),
           Figure(f"{key}.point", say("{axis}: point", axis=label),
                  tuple(estimate.axis.point_mm), "mm", decimals=2, truth=position_truth)]
    if estimate.direction_std_deg is not None:
        out.append(Figure(f"{key}.direction_std", say("{axis}: direction's one-sigma",
                                                      axis=label),
                          estimate.direction_std_deg, "°", decimals=4))
    if estimate.point_std_mm is not None:
        out.append(Figure(f"{key}.point_std", say("{axis}: position's one-sigma", axis=label),
                          estimate.point_std_mm, "mm", decimals=3))
    if estimate.circles_rms_mm is not None:
        out.append(Figure(f"{key}.circles_rms", say("{axis}: off its circles (RMS)",
                                                    axis=label),
                          estimate.circles_rms_mm, "mm", decimals=3))
    return out


def _truth_into(true: Calibration | None):
    """A function (frame, axis name) -> the true axis written in that frame, or None."""
    def find(frame: str, name: str) -> Axis | None:
        if true is None or true.turntable is None:
            return None
        axis = getattr(true.turntable.axes, name).axis
        if frame == true.turntable.frame:
            return axis
        if true.registration is not None and frame == true.registration.reference:
            return axis.moved(true.registration.main.pose)  # main -> the reference
        return None

    return find
