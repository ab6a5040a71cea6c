"""The intrinsics step: every camera that has `intrinsics` frames calibrated by Zhang's
method (`core.procedures.intrinsics`), each into `cameras.NAME`."""

from __future__ import annotations

from core.calibration.cameras import CameraIntrinsics, Coverage
from core.calibration.document import Calibration
from core.errors import DegenerateGeometry, InputError, TargetNotFound
from core.jobs import DETECTING, FITTING, Job, Progress, share
from core.messages import say
from core.pipeline.context import StepContext, StepInputs
from core.pipeline.frames import detect_frames
from core.pipeline.step import StepResult
from core.pipeline.summary import Figure, Point, Series, Summary, number
from core.twin.truth import Truth

DIST_NAMES = ("k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4",
              "τx", "τy")  # OpenCV's order


def run(context: StepContext, inputs: StepInputs) -> Job[StepResult]:
    """Calibrate every camera with intrinsics frames (or those `context.options.cameras`
    names); a camera whose target is found in none of its images stops the step."""
    from core.procedures.intrinsics import calibrate_intrinsics

    imageset, options = context.imageset, context.options
    frames = imageset.frames_of("intrinsics")
    if options.cameras:
        for name in options.cameras:
            if name not in imageset.cameras:
                raise InputError(say("no camera {name!r} in the image set (it has: {cameras})",
                                     name=name, cameras=", ".join(imageset.cameras)))
        frames = [f for f in frames if f.camera in options.cameras]
    if not frames:
        raise InputError(say("the image set has no intrinsics frames for {cameras}",
                             cameras=", ".join(options.cameras)) if options.cameras
                         else say("the image set has no intrinsics frames"))
    detected = yield from share(detect_frames(
        imageset, frames, "detecting targets", options.workers, options.cache_folder,
        missing=""), *DETECTING)
    result = StepResult(sections=[], warnings=list(detected.warnings),
                        detections=detected.detections)
    for name in dict.fromkeys(f.camera for f in frames):
        mine = [(d, imageset.targets[f.target]) for f, d in detected.found if f.camera == name]
        if not mine:
            raise _found_in_none(imageset, frames, detected, name)
        yield Progress(f"calibrating {name}", 0, 1, name, span=FITTING)
        try:
            calibrated = calibrate_intrinsics(mine, options.intrinsics, camera_name=name)
        except DegenerateGeometry as exc:  # too few views: say which frames were copies
            if not (copies := detected.copies_said(name)):
                raise
            raise DegenerateGeometry(say("{problem}; {copies}", problem=exc.message,
                                         copies=copies), exc.where) from None
        result.warnings.extend(calibrated.warnings)
        result.warnings.extend(say("{image}: rejected as an outlier ({rms_px:.3f} px RMS)",
                                   image=image, rms_px=rms)
                               for image, rms in calibrated.rejected_views.items())
        left_out = set(calibrated.rejected_views) | set(options.intrinsics.left_out)
        result.used += [(f, d) for f, d in detected.found
                        if f.camera == name and d.image not in left_out]
        std = calibrated.camera_matrix_std_px
        chosen = options.intrinsics
        result.sections.append(CameraIntrinsics(
            name=name, model=calibrated.camera, distortion_model=chosen.model,
            rms_px=calibrated.rms_px, views_used=calibrated.views_used,
            focal_std_px=(std["fx"], std["fy"]), principal_point_std_px=(std["cx"], std["cy"]),
            dist_coeffs_std=calibrated.dist_coeffs_std,
            fixed=tuple(n for n, on in (("principal_point", chosen.fix_principal_point),
                                        ("aspect_ratio", chosen.fix_aspect_ratio)) if on),
            per_view_rms_px=dict(calibrated.per_view_rms_px),
            rejected_views=dict(calibrated.rejected_views),
            left_out_views=tuple(chosen.left_out),
            coverage=Coverage(calibrated.coverage.grid, calibrated.coverage.covered_fraction,
                              calibrated.coverage.counts),
            **context.stamp(inputs)))
    return result


def _found_in_none(imageset, frames, detected, camera: str) -> TargetNotFound:
    """Why no image of `camera` gave its target: the images that could not be read (empty
    files, say) named by reason; where some were read, the target's type and grid to
    check."""
    targets = ", ".join(sorted({f"{f.target} ({_describe(imageset.targets[f.target])})"
                                for f in frames if f.camera == camera}))
    images = sum(1 for f in frames if f.camera == camera)
    unread, count = detected.unread_said(camera)
    if count == images:
        message = say("none of its {images} images could be read: {unread}", images=images,
                      unread=unread)
    else:
        message = say("the target {targets} was found in none of its {images} images: check "
                      "the target's type and grid", targets=targets, images=images)
        if unread:
            message = say("{problem}; {count} could not be read: {unread}", problem=message,
                          count=count, unread=unread)
    return TargetNotFound(message, f"camera {camera}")


def _describe(target) -> str:
    return f"{target.kind} {target.grid[0]}x{target.grid[1]}"


def summarize(calibration: Calibration, truth: Truth | None) -> list[Summary]:
    """Each camera's intrinsics: fx, fy, cx, cy ± σ (px), the distortion, the RMS, the
    views, the coverage, the per-view RMS (rejected views flagged)."""
    return [camera_summary(camera, truth.calibration.cameras.get(name) if truth else None)
            for name, camera in calibration.cameras.items()]


def camera_summary(camera: CameraIntrinsics, true: CameraIntrinsics | None) -> Summary:
    k = camera.model.camera_matrix
    stds = dict(zip(("fx", "fy"), camera.focal_std_px or (None, None), strict=True))
    stds.update(zip(("cx", "cy"), camera.principal_point_std_px or (None, None), strict=True))
    key = f"cameras.{camera.name}"
    width, height = camera.model.image_size
    figures = [Figure(f"{key}.image_size", say("image size"), f"{width} × {height}", "px")]
    for name, (i, j) in (("fx", (0, 0)), ("fy", (1, 1)), ("cx", (0, 2)), ("cy", (1, 2))):
        truth = (say("true {value} px", value=number(float(true.model.camera_matrix[i, j]), 2))
                 if true is not None else None)
        figures.append(Figure(f"{key}.{name}", name, float(k[i, j]), "px", stds[name], 2,
                              truth))
    if camera.rms_px is not None:
        figures.append(Figure(f"{key}.rms", say("RMS reprojection error"), camera.rms_px, "px",
                              decimals=3))
    if camera.views_used is not None:
        figures.append(Figure(f"{key}.views", say("views used"), camera.views_used))
    if camera.rejected_views:
        figures.append(Figure(f"{key}.rejected", say("views rejected as outliers"),
                              len(camera.rejected_views)))
    coefficients = camera.model.dist_coeffs
    coefficient_stds = (camera.dist_coeffs_std if camera.dist_coeffs_std is not None
                        else [None] * coefficients.size)
    figures += [Figure(f"{key}.{DIST_NAMES[i]}", DIST_NAMES[i], float(v), "",
                       None if s is None else float(s), 5)
                for i, (v, s) in enumerate(zip(coefficients, coefficient_stds, strict=False))]
    notes = []
    if camera.distortion_model:
        notes.append(say("distortion model {model}; held fixed: {fixed}",
                         model=camera.distortion_model, fixed=", ".join(camera.fixed))
                     if camera.fixed else say("distortion model {model}",
                                              model=camera.distortion_model))
    if camera.coverage is not None:
        cols, rows = camera.coverage.grid
        notes.append(say("coverage: {fraction:.0%} of the image ({cols}x{rows} cells)",
                         fraction=camera.coverage.covered_fraction, cols=cols, rows=rows))
        notes += [f"    {row}" for row in camera.coverage.map_rows()]
    if camera.left_out_views:
        notes.append(say("{count} view(s) left out by the operator: {views}",
                         count=len(camera.left_out_views),
                         views=", ".join(camera.left_out_views)))
    views = sorted([(image, rms, False) for image, rms in camera.per_view_rms_px.items()]
                   + [(image, rms, True) for image, rms in camera.rejected_views.items()])
    series = (Series(f"{key}.per_view_rms", f"Per-view RMS reprojection error of "
                     f"{camera.name}", "bars", "view", "RMS (px)",
                     tuple(Point(None, rms, None, image, bad) for image, rms, bad in views),
                     "rejected as an outlier"),) if views else ()
    return Summary(key, say("camera {name}: {width}x{height}", name=camera.name, width=width,
                            height=height), camera, tuple(figures),
                   tuple(notes), (), series)

