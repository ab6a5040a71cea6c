"""The offset step (seed 000): the distance of the optical centre from the pan axis, its
direction and the move, by the joint fit (the result), the coordinate-transformation
method and the closed form beside it, and the check of `offset-verify` frames
(`core.procedures.offset`, `core.procedures.offset_closed_form`)."""

from __future__ import annotations

import numpy as np

from core.calibration.document import Calibration
from core.calibration.offset import ClosedForm, OffsetCheck, OffsetFigures, OffsetSection
from core.errors import InputError
from core.jobs import DETECTING, FITTING, Job, Progress, share
from core.messages import say
from core.pipeline.context import StepContext, StepInputs
from core.pipeline.frames import detect_frames, readings_checked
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
from core.twin.truth import Truth

ROLES = ("offset", "offset-verify")
SMALL_SWEEP_STD_MM = 0.25  # a distance less certain than this cannot guide seed 000's 0.16 mm
CLOSED_FORM_PAIRS_REPORTED = 10  # seed 000 reports ten pairs


def run(context: StepContext, inputs: StepInputs) -> Job[StepResult]:
    from core.procedures.offset import (
        OffsetView,
        coordinate_transformation,
        joint_fit,
        verification,
    )
    from core.procedures.offset_closed_form import closed_form_on_frames

    imageset, options = context.imageset, context.options
    frames = [f for f in imageset.frames if f.role in ROLES]
    if not frames:
        raise InputError(say("the image set has no offset frames"))
    for index, frame in enumerate(imageset.frames):
        if frame.role in ROLES and frame.pan_deg is None:
            raise InputError(say("an offset frame needs the turntable's reading (pan_deg): "
                                 "{image}", image=frame.image), f"frames[{index}]")
    names = sorted({f.camera for f in frames})
    if len(names) > 1:
        raise InputError(say("offset frames come from several cameras ({cameras}): the "
                             "procedure is for one camera", cameras=", ".join(names)))
    targets = sorted({f.target for f in frames})
    if len(targets) > 1:
        raise InputError(say("offset frames show several targets ({targets}): the board must "
                             "stay the same", targets=", ".join(targets)))
    camera = inputs.camera(names[0]).model
    target = imageset.targets[targets[0]]
    detected = yield from share(detect_frames(imageset, frames, "detecting the offset board",
                                              options.workers, options.cache_folder,
                                              cameras={names[0]: camera}), *DETECTING)
    found, contradicted = readings_checked(imageset, detected.found, {names[0]: camera},
                                           dict.fromkeys(ROLES, "pan"))
    result = StepResult(sections=[], warnings=list(detected.warnings) + contradicted,
                        detections=detected.detections, used=found)
    views = {role: [OffsetView(f.image, f.pan_deg, d.ids, d.points_px)
                    for f, d in found if f.role == role] for role in ROLES}
    sweep = views["offset"]
    yield Progress("fitting the axis", 0, 1, span=FITTING)
    transform = coordinate_transformation(camera, target, sweep)
    methods = {"coordinate_transformation": figures_of(transform)}
    if len(sweep) >= 3:
        chosen = joint_fit(camera, target, sweep, start=transform)
        noise_px = chosen.rms_px / np.sqrt(2)
        methods = {"joint": figures_of(chosen), **methods}
    else:
        chosen, noise_px = transform, 0.3
        result.warnings.append(say("two frames only: the joint fit needs three or more; "
                                   "the result is the coordinate-transformation method's, "
                                   "without an uncertainty"))
    first = min(sweep, key=lambda v: abs(v.reading_deg))
    last = max(sweep, key=lambda v: abs(v.reading_deg - first.reading_deg))
    closed = closed_form_on_frames(camera, target.object_points(), first.ids, first.points_px,
                                   last.ids, last.points_px,
                                   last.reading_deg - first.reading_deg, noise_px)
    if not closed.assumption_holds:
        result.warnings.append(say(
            "the closed form's assumption (the offset along the optical axis, the axis "
            "parallel to the camera's y axis) does not hold here: its model misses the "
            "second view by {residual_px:.2f} px, and its {distance_mm:.2f} mm is biased; it "
            "is not the result", residual_px=closed.model_residual_px,
            distance_mm=closed.mean_mm))
    if chosen.distance_std_mm is not None and chosen.distance_std_mm > SMALL_SWEEP_STD_MM:
        result.warnings.append(_small_sweep(camera, target, sweep, chosen, noise_px))
    check = None
    if views["offset-verify"]:
        check = check_of(verification(camera, target, views["offset-verify"],
                                      chosen.axis.direction))
    readings = [v.reading_deg for v in sweep]
    result.sections.append(OffsetSection(
        camera=names[0], figures=figures_of(chosen), method=chosen.method, methods=methods,
        closed_form=ClosedForm(closed.mean_mm, closed.median_mm, closed.spread_mm,
                               int(closed.per_pair_mm.size), (first.image, last.image),
                               closed.theta_deg, closed.model_residual_px,
                               closed.assumption_holds),
        closed_form_pairs_mm=tuple(closed.per_pair_mm[:CLOSED_FORM_PAIRS_REPORTED]),
        per_frame_rms_px=dict(chosen.per_view_rms_px), frames_used=len(sweep),
        sweep_deg=(min(readings), max(readings)), verification=check,
        **context.stamp(inputs)))
    yield Progress("fitting the axis", 1, 1, span=FITTING)
    return result


def check_of(made) -> OffsetCheck:
    """A `core.procedures.offset.Verification` as the section keeps it."""
    remaining = made.remaining
    return OffsetCheck(made.frames, made.xyz_std_mm, made.centroid_mm,
                       made.max_from_centroid_mm,
                       None if remaining is None else remaining.distance_mm,
                       None if remaining is None else remaining.distance_std_mm,
                       None if remaining is None else remaining.move_camera_mm)


def aligned_offset(measured: OffsetSection, camera, target, result, by: str) -> OffsetSection:
    """The offset where a converged alignment (`core.procedures.alignment.AlignmentResult`)
    left the camera: its last sweep's fit, checked by the same sweep (the verification
    the chain counts as the alignment done). `measured`: the offset the alignment started
    from (its camera, its inputs, simulated or not); `camera`: the camera's model."""
    from core.calibration.provenance import VALID, Provenance
    from core.procedures.offset import verification

    estimate, views = result.estimate, list(result.views)
    readings = [v.reading_deg for v in views]
    provenance = Provenance.new(by, simulated=measured.provenance.simulated,
                                inputs=measured.provenance.inputs)
    return OffsetSection(
        camera=measured.camera, figures=figures_of(estimate), method=estimate.method,
        methods={"joint": figures_of(estimate)},
        per_frame_rms_px=dict(estimate.per_view_rms_px), frames_used=len(views),
        sweep_deg=(min(readings), max(readings)),
        verification=check_of(verification(camera, target, views, estimate.axis.direction)),
        provenance=provenance, validity=VALID)


def figures_of(estimate) -> OffsetFigures:
    """A `core.procedures.offset.OffsetEstimate` as the section keeps it."""
    from core.procedures.offset import move_world

    return OffsetFigures(
        estimate.distance_mm, estimate.azimuth_deg, estimate.move_camera_mm,
        move_world(estimate), estimate.distance_std_mm, estimate.azimuth_std_deg,
        estimate.axis, estimate.rms_px, estimate.reading_noise_deg,
        dict(estimate.reading_errors_deg), dict(estimate.per_pair_mm))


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
    return say("the sweep covers only {low:g} to {high:g} deg: the distance is uncertain "
               "to ±{std_mm:.2f} mm; {wider_low:g} to {wider_high:g} deg in steps of "
               "{step:g} would give ±{better_mm:.3f} mm if the board stays in view (rotvis "
               "plan offset)", low=readings[0], high=readings[-1],
               std_mm=estimate.distance_std_mm, wider_low=wider[0], wider_high=wider[-1],
               step=step, better_mm=better)


# --- the summary ---------------------------------------------------------------------------

def summarize(calibration: Calibration, truth: Truth | None) -> list[Summary]:
    """The distance ± σ, the azimuth ± σ, the move; the methods side by side; the fit's
    residuals and reading errors; the check after the move."""
    offset = calibration.offset
    if offset is None:
        return []
    real = truth.calibration.offset if truth and truth.calibration.offset else None
    figures_ = offset.figures

    def true(value: float | None, decimals: int, unit: str) -> str | None:
        return None if value is None else f"true {number(value, decimals)} {unit}"

    figures = [
        Figure("offset.distance", say("distance of the optical centre from the pan axis"),
               figures_.distance_mm, "mm", figures_.distance_std_mm, 3,
               true(real.figures.distance_mm if real else None, 3, "mm")),
        Figure("offset.azimuth", say("azimuth of the optical centre about the pan axis"),
               figures_.azimuth_deg, "°", figures_.azimuth_std_deg, 2,
               None if real is None else f"true {number(real.figures.azimuth_deg, 3)}°"),
        Figure("offset.move", say("move of the optical centre onto the axis (the camera's axes)"),
               tuple(figures_.move_camera_mm), "mm", None if figures_.move_camera_std_mm is None
               else float(np.linalg.norm(figures_.move_camera_std_mm)), 3),
        Figure("offset.move_world", say("move in the turntable's frame (dY, dZ)"),
               tuple(figures_.move_world_mm), "mm", decimals=3)]
    if figures_.rms_px is not None:
        figures.append(Figure("offset.rms", say("RMS reprojection error"), figures_.rms_px, "px",
                              decimals=3))
    if figures_.reading_noise_deg is not None:
        figures.append(Figure("offset.reading_noise", say("the readings' noise (1σ)"),
                              figures_.reading_noise_deg, "°", decimals=4))
    notes = []
    if figures_.axis_in_camera is not None:
        axis = figures_.axis_in_camera.normalized()
        notes.append(say("pan axis in the camera's frame: direction {direction}, point "
                         "{point} mm", direction=vector(axis.direction, 6),
                         point=vector(axis.point_mm, 3)))
    method_rows = []
    for name in ("adjustment", "joint", "coordinate_transformation"):
        shown = method_label(name)
        found = offset.methods.get(name)
        if found is None:
            continue
        note = "the result, above" if name == offset.method else (
            f"azimuth {number(found.azimuth_deg, 2)}°")
        if found.per_pair_mm:
            pairs = list(found.per_pair_mm.values())
            note += (f"; the first frame paired with each other one: {number(min(pairs), 2)} "
                     f"to {number(max(pairs), 2)} mm over {len(pairs)} pairs")
        method_rows.append((shown, Figure("", "", found.distance_mm, "mm",
                                          found.distance_std_mm, 3).text, note))
    closed = offset.closed_form
    if closed is not None:
        note = (f"{closed.pairs} pairs of corners, median {number(closed.median_mm, 3)} mm, "
                f"frames {' and '.join(closed.frames)} ({number(closed.theta_deg)}° apart); "
                f"its model misses the second view by {number(closed.model_residual_px, 3)} px")
        if not closed.assumption_holds:
            note += ("; its assumption (the offset along the optical axis, the axis parallel "
                     "to the camera's y axis) does not hold: biased")
        if offset.closed_form_pairs_mm:
            note += f"; the first pairs: {vector(offset.closed_form_pairs_mm, 2)} mm"
        method_rows.append(("closed form", Figure("", "", closed.mean_mm, "mm", closed.spread_mm,
                                                  3).text, note))
        figures.append(Figure("offset.closed_form",
                              say("closed form (pairs of views a turn apart)"),
                              closed.mean_mm, "mm", closed.spread_mm, 3,
                              None if closed.assumption_holds else "its assumption does not "
                              "hold: biased"))
    if "coordinate_transformation" in offset.methods:
        figures.append(Figure("offset.coordinate_transformation", say("coordinate transformation"),
                              offset.methods["coordinate_transformation"].distance_mm, "mm",
                              decimals=3))
    tables = [Table("offset.methods", "the methods on the same frames",
                    ("method", "distance ± 1σ", ""), tuple(method_rows), detail=True)
              ] if method_rows else []
    if figures_.reading_errors_deg:
        tables.append(Table("offset.reading_errors", "each frame's reading error, as the joint "
                            "fit estimates it", ("frame", "reading error"),
                            tuple((image, f"{number(value, 4)}°") for image, value in
                                  figures_.reading_errors_deg.items()), detail=True))
    series = ()
    if offset.per_frame_rms_px:
        series = (Series("offset.frame_rms", "Per-frame RMS reprojection error of the offset "
                         "fit", "bars", "frame", "RMS (px)",
                         tuple(Point(None, rms, None, image) for image, rms in
                               sorted(offset.per_frame_rms_px.items()))),)
    check = offset.verification
    if check is not None:
        sx, sy, sz = check.xyz_std_mm
        notes.append(say("check after the move, {frames} frames: optical centres within x "
                         "{x}, y {y}, z {z} mm (one sigma, PnP)", frames=check.frames,
                         x=number(sx, 3), y=number(sy, 3), z=number(sz, 3)))
        if check.distance_mm is not None:
            after = truth.distance_after_move_mm if truth else None
            figures.append(Figure("offset.after_move", say("distance to the axis after the move"),
                                  check.distance_mm, "mm", check.distance_std_mm, 3,
                                  None if after is None else f"true {number(after, 3)} mm"))
        if check.move_camera_std_mm is not None:
            figures.append(Figure(
                "offset.after_move_move", "move still to make after it (the camera's axes)",
                tuple(check.move_camera_mm), "mm",
                float(np.linalg.norm(check.move_camera_std_mm)), 3))
    if not offset.method:
        title = say("offset of camera {camera}", camera=offset.camera)
    elif offset.sweep_deg:
        title = say("offset of camera {camera} ({method}, {frames} frames, {start} to {end}°)",
                    camera=offset.camera, method=method_label(offset.method),
                    frames=offset.frames_used, start=number(offset.sweep_deg[0]),
                    end=number(offset.sweep_deg[1]))
    else:
        title = say("offset of camera {camera} ({method}, {frames} frames)",
                    camera=offset.camera, method=method_label(offset.method),
                    frames=offset.frames_used)
    return [Summary("offset", title, offset, tuple(figures), tuple(notes), tuple(tables),
                    series)]
