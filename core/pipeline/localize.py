"""The localize step (seed 001): every `position` of the `localize` frames in the main
camera's frame at pan = tilt = 0, through the calibrated axes (`core.procedures.localize`):
the turntable section's two axes, or, for a single-axis turntable, the pan axis the
offset step found."""

from __future__ import annotations

import numpy as np

from core.calibration.document import Calibration
from core.calibration.localization import LocalizationSection, LocatedPosition
from core.errors import InputError, TargetNotFound
from core.jobs import DETECTING, FITTING, Job, Progress, share
from core.messages import say
from core.pipeline.context import StepContext, StepInputs
from core.pipeline.frames import detect_frames, one_target
from core.pipeline.step import StepResult
from core.pipeline.summary import Figure, Summary, Table, number
from core.twin.truth import Truth

ROLES = ("localize",)


def calibrated_turntable(inputs: StepInputs):
    """The axes in the main frame as localization takes them
    (`core.procedures.localize.CalibratedTurntable`): the turntable section's, else the
    pan axis of the offset step (a single-axis turntable)."""
    from core.procedures.localize import CalibratedTurntable

    table = inputs.calibration.turntable
    if table is not None:
        inputs.take(table)
        if table.frame != "main":
            raise InputError(say("the turntable's axes are in frame {frame}, not in the main "
                                 "camera's: register the main camera (register shots) so that "
                                 "they can be carried into it", frame=table.frame), "turntable")

        def std(estimate) -> tuple[float, float]:
            return (estimate.direction_std_deg or 0.0, estimate.point_std_mm or 0.0)

        pan, tilt = table.axes.pan, table.axes.tilt
        return CalibratedTurntable(pan.axis, tilt.axis if tilt else None, std(pan),
                                   std(tilt) if tilt else (0.0, 0.0),
                                   table.reading_noise_deg or 0.0,
                                   dict(table.calibrated_range_deg))
    offset = inputs.calibration.offset
    if offset is not None and offset.figures.axis_in_camera is not None:
        inputs.take(offset)
        return CalibratedTurntable(offset.figures.axis_in_camera, None,
                                   reading_noise_deg=offset.figures.reading_noise_deg or 0.0)
    raise InputError(say("the calibration has no turntable axes (a turntable section, or the "
                         "offset step's pan axis): run the axes step first or give --calib"))


def check_inputs(calibration: Calibration, camera: str = "main") -> None:
    """What the step will read of `calibration` (the axes, `camera`'s intrinsics), checked
    now as the step checks them: `core.errors.StaleInput` for a stale one, InputError for
    one missing; so that a front end says it before frames are taken that the step would
    refuse to locate."""
    inputs = StepInputs(calibration, "localize", allow_stale=False)
    calibrated_turntable(inputs)
    inputs.camera(camera)


def run(context: StepContext, inputs: StepInputs) -> Job[StepResult]:
    from core.procedures.localize import LocalizeView, locate

    imageset, options = context.imageset, context.options
    frames = imageset.frames_of("localize")
    table = calibrated_turntable(inputs)
    for index, frame in enumerate(imageset.frames):
        if frame.role != "localize":
            continue
        if frame.position is None or frame.pan_deg is None:
            raise InputError(say("a localize frame needs its position and pan_deg: {image}",
                                 image=frame.image),
                             f"frames[{index}]")
        if table.tilt is not None and frame.tilt_deg is None:
            raise InputError(say("a localize frame needs tilt_deg on a two-axis turntable: "
                                 "{image}", image=frame.image), f"frames[{index}]")
        if table.tilt is None and frame.tilt_deg:
            raise InputError(say("the calibration has the pan axis only, but the frame was "
                                 "taken at tilt {tilt:g} deg: {image}",
                                 tilt=frame.tilt_deg, image=frame.image),
                             f"frames[{index}]")
    names = sorted({f.camera for f in frames})
    if len(names) > 1:
        raise InputError(say("localize frames come from several cameras ({cameras}): only the "
                             "camera on the turntable locates", cameras=", ".join(names)))
    intrinsics = inputs.camera(names[0])
    detected = yield from share(detect_frames(imageset, frames, "detecting the targets",
                                              options.workers, options.cache_folder,
                                              cameras={names[0]: intrinsics.model}), *DETECTING)
    result = StepResult(sections=[], warnings=list(detected.warnings),
                        detections=detected.detections, used=list(detected.found))
    for frame in frames:
        for axis in ("pan", "tilt"):
            low, high = table.ranges_deg.get(axis, (-np.inf, np.inf))
            reading = getattr(frame, f"{axis}_deg") or 0.0
            if not low - 1e-9 <= reading <= high + 1e-9:
                result.warnings.append(say(
                    "{image}: {axis} {reading:g} deg is outside the range the axes were "
                    "calibrated over ({low:g} to {high:g} deg)", image=frame.image,
                    axis=axis, reading=reading, low=low, high=high))
    positions = list(dict.fromkeys(f.position for f in frames))
    located = {}
    for k, name in enumerate(positions):
        yield Progress("locating", k, len(positions), name, span=FITTING)
        mine = [(f, d) for f, d in detected.found if f.position == name]
        if not mine:
            count = sum(f.position == name for f in frames)
            result.warnings.append(say("position {name}: the target was found in none of its "
                                       "{count} frame(s); not located", name=name,
                                       count=count))
            continue
        target = one_target(imageset, [f.target for f, _ in mine], f"position {name}'s")
        views = [LocalizeView(f.image, name, f.pan_deg, f.tilt_deg or 0.0, d.ids, d.points_px)
                 for f, d in mine]
        found = locate(name, views, intrinsics.model, target, table, intrinsics.spread())
        located[name] = LocatedPosition(found.xyz_mm, found.covariance, found.frames,
                                        found.rms_px, tuple(found.images),
                                        found.circle_bias_px or None,
                                        found.circle_bias_shift_mm if found.circle_bias_px
                                        else None)
    yield Progress("locating", len(positions), len(positions), span=FITTING)
    if not located:
        raise TargetNotFound(say("the target was found in no localize frame"))
    result.sections.append(LocalizationSection(
        frame="main", turntable="two-axis" if table.tilt is not None else "pan only",
        positions=located, **context.stamp(inputs)))
    return result


def _distance_text(located, start: str, end: str) -> str:
    distance, std = located.distance_between(start, end)
    return Figure("", "", distance, "", std, 3).text


def summarize(calibration: Calibration, truth: Truth | None) -> list[Summary]:
    """Every position's xyz ± σ (mm), its frames, RMS and circle-centre bias; the error
    against the truth where it is known."""
    located = calibration.localization
    if located is None:
        return []
    true = (truth.calibration.localization.positions
            if truth and truth.calibration.localization else {})
    figures, rows, errors = [], [], []
    for name, p in located.positions.items():
        real = true.get(name)
        off = None
        if real is not None:
            errors.append(float(np.linalg.norm(p.xyz_mm - real.xyz_mm)))
            off = say("off the truth by {distance} mm", distance=number(errors[-1], 3))
        figures.append(Figure(f"localization.{name}", say("position {name}", name=name),
                              tuple(p.xyz_mm), "mm", p.radial_std_mm, 2, off))
        stds = p.xyz_std_mm if p.xyz_std_mm is not None else (None, None, None)
        bias = ("" if p.circle_bias_px is None else
                f"{number(p.circle_bias_px, 3)} px ({number(p.circle_bias_shift_mm, 3)} mm)")
        rows.append((name, *(Figure("", "", float(v), "", s, 2).text
                             for v, s in zip(p.xyz_mm, stds, strict=True)),
                     "" if p.radial_std_mm is None else number(p.radial_std_mm, 3),
                     "" if p.frames is None else str(p.frames),
                     "" if p.rms_px is None else number(p.rms_px, 3), bias,
                     ", ".join(p.images)))
    notes = []
    if errors:
        notes.append(say("off the truth: mean {mean} mm, largest {largest} mm",
                         mean=number(float(np.mean(errors)), 3),
                         largest=number(float(np.max(errors)), 3)))
    corrected = [p for p in located.positions.values() if p.circle_bias_px is not None]
    if corrected:
        worst = max(corrected, key=lambda p: p.circle_bias_px)
        notes.append(say("circle-centre bias corrected: up to {bias_px} px ({shift_mm} mm)",
                         bias_px=number(worst.circle_bias_px, 3),
                         shift_mm=number(worst.circle_bias_shift_mm, 3)))
    title = (say("positions in {frame} ({turntable} turntable)", frame=located.frame,
                 turntable=located.turntable) if located.turntable
             else say("positions in {frame}", frame=located.frame))
    table = Table("localization.positions", "the centroid of the target's points; the full "
                  "covariances are in the file (covariance_mm2)",
                  ("position", "x ± 1σ (mm)", "y ± 1σ (mm)", "z ± 1σ (mm)", "σ (mm, √trace)",
                   "frames", "RMS (px)", "circle-centre bias corrected", "images"), tuple(rows),
                  detail=True)
    names = list(located.positions)
    pairs = tuple((f"{a}–{b}", _distance_text(located, a, b))
                  for k, a in enumerate(names) for b in names[k + 1:]
                  if located.positions[a].covariance_mm2 is not None
                  and located.positions[b].covariance_mm2 is not None)
    tables = (table,) + ((Table(
        "localization.distances", "every distance between two positions, its σ from the "
        "positions' joint covariance" if located.covariance is not None else
        "every distance between two positions, its σ treating them as independent",
        ("between", "distance ± 1σ (mm)"), pairs, detail=True),) if pairs else ())
    return [Summary("localization", title, located, tuple(figures), tuple(notes), tables)]

