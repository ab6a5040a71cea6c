"""The joint adjustment after the steps (the default of `rotvis batch` and the wizards):
every frame the steps used, in one least-squares problem started from their sections
(`core.procedures.adjustment`), and their sections written again with its figures and
one-sigmas (method "adjustment"), so that every σ comes from one covariance.

Circle-grid dots are corrected for the bias of their ellipse centres at the first
solution and the problem solved again; a frame whose RMS is over `OUTLIER_FACTOR` times
the median of its kind is left out (at most `MOST_LEFT_OUT` of the frames) with a
warning, as the steps do.

The fit reports progress at every evaluation (`core.procedures.checkpoints`), and the
sections are written one at a time, so that a cancel is seen within one evaluation.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from core.calibration.cameras import DISTORTION_PARAMETERS, CameraIntrinsics
from core.calibration.covariance import NamedCovariance
from core.calibration.document import Calibration
from core.calibration.localization import LocalizationSection
from core.calibration.offset import OffsetFigures, OffsetSection
from core.calibration.provenance import new_id
from core.calibration.rig import Registration, RigSection
from core.calibration.section import Section
from core.calibration.turntable import AngleError, AxesInFrame, AxisEstimate, TurntableSection
from core.errors import DegenerateGeometry, InputError
from core.geometry.kinematics import Pose
from core.jobs import Job, Progress
from core.messages import say
from core.pipeline.context import StepContext
from core.pipeline.frames import display_path
from core.pipeline.step import StepResult
from core.procedures.checkpoints import Checkpoint, fit_job

METHOD = "adjustment"
OUTLIER_FACTOR = 3.0
MOST_LEFT_OUT = 0.1  # of the frames
STAGE = "the joint adjustment"


def adjust_jointly(context: StepContext, results: dict[str, StepResult],
                   calibration: Calibration) -> Job[StepResult]:
    """The steps' sections (in `results`, over `calibration`, the calibration after the
    steps) adjusted jointly: a StepResult with the new sections and the warnings. It
    sees only the sections the steps computed or took as inputs (never one they did not
    check, stale, say). Where
    the frames do not tie together (a camera's frames with nothing placing it, say) or do
    not determine every unknown together, the steps' own results stand, with a warning
    that says so."""
    used, repeated = _each_image_once(context, [pair for result in results.values()
                                                for pair in result.used])
    computed = {s.address for result in results.values() for s in result.sections}
    steps_sections = [s for result in results.values() for s in result.sections]
    if not used:
        return StepResult(steps_sections, repeated)
    yield Progress(STAGE, 0, 1)
    taken = {i for s in steps_sections for i in s.provenance.inputs}
    known = Calibration().with_results(  # what the steps computed or took, nothing else
        [s for s in calibration.sections() if s.address in computed
         or s.provenance.id in taken])
    try:
        figures, solution, first, corrected, left_out = yield from fit_job(
            STAGE, _solved, context, used, known, computed)
    except (DegenerateGeometry, InputError) as exc:  # the frames do not tie together
        return StepResult(steps_sections, repeated + [
            f"the joint adjustment could not be made ({exc}); the steps' own fits are kept"],
            used=used)
    warnings = repeated + [f"{display_path(context.imageset.path_of(image))}: its RMS "
                           f"{rms:.3f} px in the joint adjustment is over "
                           f"{OUTLIER_FACTOR:g} times that of its kind; left out"
                           for image, (_, rms) in left_out.items()]
    renamed = {s.provenance.id: new_id() for s in steps_sections}
    sections = []
    for section in steps_sections:
        sections.append(rewritten(section, figures, solution, used, left_out, corrected,
                                  first, _restamped(section, renamed)))
        yield Progress(STAGE, 0, 1)
    yield Progress(STAGE, 1, 1)
    return StepResult(sections, warnings, used=[p for p in used if p[0].image not in left_out])


def _each_image_once(context: StepContext, used: list) -> tuple[list, list[str]]:
    """The steps' frames with each image (by content) once, and a warning for each frame
    left: where two steps used one image (an offset frame listed as an intrinsics view
    too, say), the later step's frame, which ties it to more unknowns (its camera's
    intrinsics are in the adjustment either way); counted twice, it would shrink every
    sigma."""
    last = {d.digest or f.image: f for f, d in used}
    kept, warnings = [], []
    for frame, detection in used:
        chosen = last[detection.digest or frame.image]
        if chosen is frame:
            kept.append((frame, detection))
        else:
            warnings.append(say(
                "{image} ({role}): the same image as the {other_role} frame {other}; "
                "counted once in the joint adjustment",
                image=display_path(context.imageset.path_of(frame.image)), role=frame.role,
                other_role=chosen.role,
                other=display_path(context.imageset.path_of(chosen.image))))
    return kept, warnings


def _solved(context: StepContext, used, calibration: Calibration, computed: set[str],
            checkpoint: Checkpoint):
    """The adjustment solved, again with the circle grids' bias corrected and the
    disagreeing frames left out when there are any: (its figures, its solution, the
    first solution's state, the corrections by image, the frames left out). `checkpoint`
    is passed before every evaluation."""
    from core.procedures.adjustment.assembly import assemble
    from core.procedures.adjustment.covariance import covariance
    from core.procedures.adjustment.figures import JointFigures
    from core.procedures.adjustment.solver import adjust

    options = context.options.intrinsics
    assembled = assemble(context.imageset, used, calibration, computed, options)
    solution = adjust(assembled.problem, assembled.start, checkpoint=checkpoint)
    first = solution.state
    corrected = _circle_corrections(assembled, solution.state)
    left_out = _outlying_frames(assembled, solution)
    if corrected or left_out:
        kept = [(f, d) for f, d in used if f.image not in left_out]
        assembled = assemble(context.imageset, kept, calibration, computed, options,
                             corrections=corrected)
        solution = adjust(assembled.problem, assembled.start.started_from(solution.state),
                          after=solution, checkpoint=checkpoint)
    figures = JointFigures(assembled, solution.state,
                           covariance(assembled.problem, solution, checkpoint))
    return figures, solution, first, corrected, left_out


def _restamped(section: Section, renamed: dict[str, str]) -> dict:
    """The provenance of a section written again by the adjustment: a new identity, and
    its inputs as the step had them, those computed in this run by their new identities
    (the adjustment estimates them together; what each depends on stays as it was)."""
    provenance = section.provenance
    return {"provenance": replace(provenance, id=renamed[provenance.id], inputs=tuple(
        renamed.get(i, i) for i in provenance.inputs)), "validity": section.validity}


# --- the frames' corrections and outliers ---------------------------------------------------

def _circle_corrections(assembled, state) -> dict[str, np.ndarray]:
    """For every image of a circle grid: its dots' ellipse-centre bias (N, 2) px at
    `state`, to be taken off their detections."""
    from core.geometry.circle_bias import ellipse_centre_bias_px

    out = {}
    for observation in assembled.problem.observations:
        frame = assembled.frames[observation.image]
        target = assembled.imageset.targets[frame.target]
        if target.kind not in ("circles", "acircles"):
            continue
        origin_and_axes = np.vstack([np.zeros(3), np.eye(3)])
        carried = origin_and_axes
        for link in observation.links:
            carried = link.apply(carried, state)
        rotation = (carried[1:] - carried[0]).T
        model = state[observation.camera].model
        out[observation.image] = ellipse_centre_bias_px(
            model.camera_matrix, rotation, carried[0], observation.object_points[:, :2],
            target.dot_diameter_mm / 2)
    return out


def _outlying_frames(assembled, solution) -> dict[str, tuple[str, float]]:
    """Frames whose RMS (px) is over OUTLIER_FACTOR times the median of the frames of
    their camera and role, worst first, at most MOST_LEFT_OUT of them: {image: (role,
    RMS)}."""
    rms = {}
    kinds: dict[tuple[str, str], list[float]] = {}
    for observation, error in zip(assembled.problem.observations,
                                  solution.evaluation.pixel_residuals, strict=True):
        value = float(np.sqrt(np.mean(error ** 2) * 2))
        rms[observation.image] = value
        kinds.setdefault((observation.camera, observation.role), []).append(value)
    median = {kind: float(np.median(values)) for kind, values in kinds.items()}
    far = sorted(((o.image, (o.role, rms[o.image])) for o in assembled.problem.observations
                  if rms[o.image] > OUTLIER_FACTOR * median[(o.camera, o.role)]),
                 key=lambda item: -item[1][1])
    return dict(far[:int(MOST_LEFT_OUT * len(rms))])


# --- the sections, written again -------------------------------------------------------------

def rewritten(section: Section, figures, solution, used, left_out, corrected, first, stamp
              ) -> Section:
    """`section` written again with the adjustment's figures and one-sigmas (`figures`, a
    `JointFigures`, at `solution`): `used`, the frames and detections adjusted,
    `left_out` those it left out {image: (role, RMS)}, `corrected` the circle grids'
    corrections by image, `first` the state before them; `stamp`, its provenance and
    validity. A section of another kind is returned as it is."""
    if isinstance(section, CameraIntrinsics):
        return _camera(section, figures, solution, stamp)
    if isinstance(section, RigSection):
        return _rig(section, figures, solution, stamp)
    if isinstance(section, Registration):
        return replace(section, main=_placed(figures, solution, "pose main", "register"),
                       **stamp)
    if isinstance(section, TurntableSection):
        return _turntable(section, figures, solution, used, left_out, stamp)
    if isinstance(section, OffsetSection):
        return _offset(section, figures, solution, stamp)
    if isinstance(section, LocalizationSection):
        return _localization(section, figures, solution, corrected, first, stamp)
    return section


def _rms(solution, figures, keep) -> tuple[float | None, dict[str, float]]:
    """The RMS (px) over the observations `keep(observation)` and each one's."""
    per, squares, count = {}, 0.0, 0
    for observation, error in zip(figures.assembled.problem.observations,
                                  solution.evaluation.pixel_residuals, strict=True):
        if keep(observation):
            per[observation.image] = float(np.sqrt(np.mean(error ** 2) * 2))
            squares += float(np.sum(error ** 2))
            count += len(error)
    return (float(np.sqrt(squares / count)) if count else None), per


def _camera(section: CameraIntrinsics, figures, solution, stamp) -> CameraIntrinsics:
    from core.procedures.adjustment.assembly import intrinsics_key

    key = intrinsics_key(section.name)
    if key not in figures.state or not figures.state.sizes[key]:
        return section
    intrinsics = figures.state[key]
    block = figures.block(key)
    names = tuple(DISTORTION_PARAMETERS[int(n[1:])] if n.startswith("d") else n
                  for n in intrinsics.free)
    named = NamedCovariance(names, block)
    k = intrinsics.model.camera_matrix

    def std(name: str) -> float:
        if name in names:
            return named.std(name)
        if name in ("fx", "fy") and "f" in names:  # fx in its ratio to fy
            return named.std("f") * (k[0, 0] / k[1, 1] if name == "fx" else 1.0)
        return 0.0

    distortion = np.array([std(n) for n in DISTORTION_PARAMETERS[:intrinsics.model.dist_coeffs
                                                                   .size]])
    rms, per_view = _rms(solution, figures, lambda o: o.camera == key and
                         o.role == "intrinsics")
    noise = {group.removeprefix(f"{key} "): value for group, value in solution.noise_px.items()
             if group.startswith(f"{key} ")}  # the groups "intrinsics NAME KIND ROLE"
    return replace(section, model=intrinsics.model, focal_std_px=(std("fx"), std("fy")),
                   principal_point_std_px=(std("cx"), std("cy")), dist_coeffs_std=distortion,
                   covariance=named, rms_px=rms if rms is not None else section.rms_px,
                   per_view_rms_px=per_view or section.per_view_rms_px,
                   corner_noise_px=noise, **stamp)


def _placed(figures, solution, key: str, role: str):
    placed = figures.pose(key)
    camera = "main" if key.startswith("pose main") else key.split(" ", 1)[1]
    rms, per = _rms(solution, figures, lambda o: o.role == role and
                    o.camera == f"intrinsics {camera}")
    return replace(placed, rms_px=rms, views=len(per) or None)


def _rig(section: RigSection, figures, solution, stamp) -> RigSection:
    cameras = {name: _placed(figures, solution, f"pose {name}", "rig")
               for name in section.cameras if f"pose {name}" in figures.state}
    rms, _ = _rms(solution, figures, lambda o: o.role == "rig")
    return replace(section, cameras={**section.cameras, **cameras}, rms_px=rms, **stamp)


def _axis_estimate(figures, key: str, in_main: bool, circles_rms_mm: float | None
                   ) -> AxisEstimate:
    axis, direction_std_deg, point_std_mm = figures.axis_and_std(key, in_main=in_main)
    return AxisEstimate(axis, direction_std_deg, point_std_mm, circles_rms_mm)


def _circles_rms_mm(figures, used, left_out, key: str) -> float | None:
    """How far the board points of axis `key`'s sweep (PnP in each of its frames the
    adjustment kept, with the adjusted intrinsics and camera poses) lie from circles about
    the adjusted axis (mm; `core.procedures.axes.sweep_rms_mm`, as the axes step measures
    it about its own fit); None where the adjustment has no such frames."""
    from core.procedures.adjustment.assembly import PAN, intrinsics_key, pose_key
    from core.procedures.axes import AxisView, sweep_rms_mm

    role = "axis-pan" if key == PAN else "axis-tilt"
    swept = [(f, d) for f, d in used if f.role == role and f.image not in left_out]
    if not swept or key not in figures.state:
        return None
    state = figures.state
    models = {f.camera: state[intrinsics_key(f.camera)].model for f, _ in swept}
    poses = {name: state[pose_key(name)] if pose_key(name) in state else Pose.identity()
             for name in models}  # in the world; its own camera at the identity
    views = [AxisView(f.camera, f.image, f.shot, f.pan_deg, f.tilt_deg, d.ids, d.points_px)
             for f, d in swept]
    target = figures.assembled.imageset.targets[swept[0][0].target]
    return sweep_rms_mm(views, models, poses, target, state[key].normalized())


def _axes_in(figures, frame: str, before: AxesInFrame | None, in_main: bool,
             circles_rms_mm: dict[str, float | None]) -> AxesInFrame:
    from core.procedures.adjustment.assembly import PAN, TILT, TURNTABLE_BOARD

    tilt = None
    if TILT in figures.state:
        tilt = _axis_estimate(figures, TILT, in_main, circles_rms_mm[TILT])
    centre = None
    if before is not None and before.board_centre_at_zero_mm is not None and \
            TURNTABLE_BOARD in figures.state:
        board = figures.state[TURNTABLE_BOARD]
        into = figures.main_in_world(figures.state).inverse() if in_main else None
        target = figures.assembled.imageset.targets[next(
            f.target for f in figures.assembled.frames.values() if f.role.startswith("axis"))]
        centre = board.apply(target.object_points().mean(axis=0))
        centre = into.apply(centre) if into is not None else centre
    return AxesInFrame(frame, _axis_estimate(figures, PAN, in_main, circles_rms_mm[PAN]),
                       tilt, centre)


def axes_covariance(figures) -> NamedCovariance:
    """The joint covariance of the axes in main (each: its direction towards e1, e2 (rad)
    and its point along them (mm), e1, e2 = `Axis.across()` of the axis as written) and
    the main camera's intrinsics (px and OpenCV's coefficients), which localization of
    later frames takes together."""
    from core.procedures.adjustment.assembly import PAN, TILT, intrinsics_key
    from core.procedures.adjustment.parameters import AXIS
    from core.procedures.adjustment.problem import prior_difference

    state = figures.state
    axes = [key for key in (PAN, TILT) if key in state]
    nominal = {key: figures.axis(key, in_main=True)[0] for key in axes}
    camera = intrinsics_key("main")
    free = state[camera].free if camera in state else ()
    names = [f"{key.split()[1]}.{part}" for key in axes for part in
             ("direction_e1", "direction_e2", "point_e1", "point_e2")]
    names += [f"main.{DISTORTION_PARAMETERS[int(n[1:])] if n.startswith('d') else n}"
              for n in free]

    def values(s) -> np.ndarray:
        into = figures.main_in_world(s).inverse()
        parts = [prior_difference(AXIS, s[key].moved(into), nominal[key]) for key in axes]
        if free:
            base = state[camera]
            parts.append(prior_difference("intrinsics", s[camera], base))
        return np.concatenate(parts)

    _, covariance = figures.figure(values, axes + figures.main_keys() + [camera])
    return NamedCovariance(tuple(names), covariance)


def _turntable(section: TurntableSection, figures, solution, used, left_out, stamp
               ) -> TurntableSection:
    from core.procedures.adjustment.assembly import PAN, TILT, shot_readings_key

    circles = {key: _circles_rms_mm(figures, used, left_out, key) for key in (PAN, TILT)}
    in_reference = None
    if figures.assembled.world != "main":
        in_reference = _axes_in(figures, figures.assembled.world, section.in_reference, False,
                                circles)
    in_main = None  # the axes in main, where the main camera is placed
    if figures.places_main:
        in_main = _axes_in(figures, "main", section.axes if section.axes.frame == "main"
                           else None, True, circles)
    skew = miss = (None, None)
    if TILT in figures.state:
        skew, miss = figures.skew_and_miss()
    asked = [(e, shot_readings_key(e.shot)) for e in section.angle_errors]
    asked = [(e, key) for e, key in asked if key in figures.state]
    found = figures.reading_errors([key for _, key in asked])
    errors = []
    for shot_error, key in asked:
        value, std = found[key]
        errors.append(AngleError(shot_error.shot, shot_error.pan_deg, shot_error.tilt_deg,
                                 float(value[0]), float(value[1]) if value.size > 1 else 0.0,
                                 float(std[0]), float(std[1]) if std.size > 1 else None))
    rms, per = _rms(solution, figures, lambda o: o.role in ("axis-pan", "axis-tilt"))
    return replace(section, axes=in_main or in_reference, in_reference=in_reference,
                   method=METHOD, rms_px=rms, skew_deg=skew[0], skew_std_deg=skew[1],
                   miss_distance_mm=miss[0], miss_distance_std_mm=miss[1],
                   reading_noise_deg=solution.reading_noise_deg, angle_errors=tuple(errors),
                   frame_rms_px=per, frames_used=len(per),
                   covariance=axes_covariance(figures) if figures.places_main else None,
                   frames_left_out={**section.frames_left_out, **_of_roles(
                       left_out, ("axis-pan", "axis-tilt"))},
                   **stamp)


def _of_roles(left_out: dict[str, tuple[str, float]], roles) -> dict[str, float]:
    """The frames the adjustment left out that have one of `roles`, with their RMS."""
    return {image: rms for image, (role, rms) in left_out.items() if role in roles}


def _offset_figures(figures, solution, moved: bool) -> tuple[OffsetFigures, dict]:
    """The offset's figures before the move (or after it) and each frame's RMS (px)."""
    from core.procedures.adjustment.assembly import PAN, readings_key
    from core.procedures.offset import move_world

    value, covariance = figures.offset(moved)
    std = np.sqrt(np.diag(covariance))
    axis = figures.state[PAN].moved(figures.main_in_world(figures.state, moved).inverse())
    rms, per = _rms(solution, figures, lambda o: o.role == ("offset-verify" if moved else
                                                           "offset"))
    errors = {image: float(figures.state[readings_key(figures.assembled.frames[image])][0])
              for image in per}
    made = OffsetFigures(float(value[0]), float(value[1]), value[2:], (0.0, 0.0),
                         float(std[0]), float(std[1]), axis, rms, solution.reading_noise_deg,
                         errors, move_camera_std_mm=std[2:])
    return replace(made, move_world_mm=move_world(made)), per


def _offset(section: OffsetSection, figures, solution, stamp) -> OffsetSection:
    from core.procedures.adjustment.assembly import MOVED_MAIN

    made, per = _offset_figures(figures, solution, False)
    made = replace(made, per_pair_mm=section.figures.per_pair_mm)  # the step's, per pair
    check = section.verification
    if check is not None and MOVED_MAIN in figures.state:
        after, _ = _offset_figures(figures, solution, True)
        check = replace(check, distance_mm=after.distance_mm,
                        distance_std_mm=after.distance_std_mm,
                        move_camera_mm=after.move_camera_mm,
                        move_camera_std_mm=after.move_camera_std_mm)
    return replace(section, figures=made, method=METHOD,
                   methods={METHOD: made, **section.methods},
                   per_frame_rms_px=per, frames_used=len(per), verification=check, **stamp)


def _localization(section: LocalizationSection, figures, solution, corrected, first, stamp
                  ) -> LocalizationSection:
    located = {}
    names = [n for n in section.positions if f"target {n}" in figures.state]
    centroids = {name: figures.centroid(name) for name in names}
    xyz, covariance = figures.positions_and_covariance(centroids)
    uncorrected = figures.positions_at(first, centroids)
    for k, name in enumerate(names):
        before = section.positions[name]
        rms, per = _rms(solution, figures, lambda o, n=name: o.role == "localize" and
                        figures.assembled.frames[o.image].position == n)
        bias = [np.abs(corrected[i]).max() for i in per if i in corrected]
        located[name] = replace(
            before, xyz_mm=xyz[name], covariance_mm2=covariance[3 * k:3 * k + 3,
                                                                3 * k:3 * k + 3],
            frames=len(per), rms_px=rms, images=tuple(per),
            circle_bias_px=float(max(bias)) if bias else None,
            circle_bias_shift_mm=float(np.linalg.norm(xyz[name] - uncorrected[name]))
            if bias else None)
    coordinates = tuple(f"{n}.{axis}" for n in names for axis in "xyz")
    return replace(section, positions={**section.positions, **located},
                   covariance=NamedCovariance(coordinates, covariance), **stamp)
