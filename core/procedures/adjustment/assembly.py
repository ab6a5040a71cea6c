"""The joint adjustment of an image set, put together: every frame a step used, as an
observation with its chain of links, and the start of every unknown from the sections
the sequential steps computed (and PnP, for each board).

The frame everything is written in (`world`) is the reference camera aux1 when the set
has auxiliary cameras' frames, else the main camera at pan = tilt = 0 before any move
("main"). The unknowns ("blocks"):
- "intrinsics NAME": each camera's intrinsics and distortion;
- "pose NAME": each auxiliary camera but aux1 in aux1, "pose main" the main camera at
  pan = tilt = 0 in aux1 (its mount), "pose main moved" its mount after the move of
  the offset check (offset-verify frames);
- "axis pan", "axis tilt": the axes in the world, the tilt axis at pan = 0;
- a board's pose in the frame it is fixed to: "board IMAGE" for an intrinsics view (in
  its camera), "board shot S" for a rig or register shot (in the world), "board
  turntable" (the board on the turntable at pan = tilt = 0), "board TARGET" for the
  offset sweep's static board, "target POSITION" for a localized position;
- "readings S": the reading errors of a shot (pan, and tilt when there is a tilt axis;
  deg), whose prior is the readings' noise.

The chains, applied to the target's points (mm) in turn:
- intrinsics view: board in its camera;
- rig / register shot: board in the world, then into the camera (none for aux1);
- axis sweep: the board on the turntable at zero, turned by tilt then pan (its reading
  plus error), then into the auxiliary camera;
- offset, offset-verify and localize: the static board in the world, then the camera's
  turn undone (pan, then tilt, backwards), then into the main camera's mount.

The images of one shot are one cluster (their errors share the shot's reading errors),
an image without a shot its own; the frames of one localized position are one cluster,
so that the target's pose is local to it (see `covariance`).

A section the steps did not compute in this run (given with the set or by --calib)
enters as a prior with its covariance; one without any uncertainty is held fixed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.calibration.document import Calibration
from core.detection.images import Detection
from core.errors import InputError
from core.formats.imageset import Frame, ImageSet
from core.geometry.kinematics import Axis, Pose, turntable_motion
from core.geometry.pnp import board_pose
from core.messages import say
from core.procedures.adjustment.links import Placed, Seen, Turned
from core.procedures.adjustment.parameters import Intrinsics, State
from core.procedures.adjustment.problem import JointProblem, Observation, Prior
from core.procedures.intrinsics import IntrinsicsOptions

REFERENCE = "aux1"
AUX_ROLES = ("rig", "register", "axis-pan", "axis-tilt")
TURNED_ROLES = ("axis-pan", "axis-tilt", "offset", "offset-verify", "localize")
MAIN_ROLES = ("offset", "offset-verify", "localize")


@dataclass
class Assembled:
    """The problem, its start, and what the figures are read back with: the world's
    name, each observation's frame, the image set (its targets), and whether there is
    a tilt axis."""

    problem: JointProblem
    start: State
    world: str
    frames: dict[str, Frame]
    imageset: ImageSet
    has_tilt: bool


def intrinsics_key(camera: str) -> str:
    return f"intrinsics {camera}"


def pose_key(camera: str) -> str:
    return f"pose {camera}"


MOVED_MAIN = "pose main moved"
PAN, TILT = "axis pan", "axis tilt"
TURNTABLE_BOARD = "board turntable"


def shot_readings_key(shot: int) -> str:
    return f"readings {shot}"


def readings_key(frame: Frame) -> str:
    """The reading errors' block of a frame: its shot's, or its own without a shot."""
    return shot_readings_key(frame.shot) if frame.shot is not None else \
        f"readings {frame.image}"


def assemble(imageset: ImageSet, used: list[tuple[Frame, Detection]],
             calibration: Calibration, computed: set[str],
             options: IntrinsicsOptions = IntrinsicsOptions(),
             corrections: dict[str, np.ndarray] | None = None) -> Assembled:
    """The joint problem over the frames `used` (as the steps used them) from the
    calibration after the steps; `computed`: the addresses of the sections computed in
    this run (the others are priors); `corrections`: by image, what to take off its
    detected points (px; the circle grids' ellipse-centre bias)."""
    frames = {f.image: f for f, _ in used}
    roles = {f.role for f, _ in used}
    world = REFERENCE if roles & set(AUX_ROLES) else "main"
    table = calibration.turntable
    turned = bool(roles & set(TURNED_ROLES))
    axes = _start_axes(calibration, world, turned)
    has_tilt = TILT in axes
    if turned and PAN not in axes:
        raise InputError(say("the joint adjustment needs the pan axis: no turntable or offset "
                             "section to start it from"))
    values: dict[str, object] = {}
    priors: list[Prior] = []
    held: set[str] = set()  # given without an uncertainty: known
    cameras = sorted({f.camera for f, _ in used})
    if table is not None and "turntable" not in computed:
        turntable_prior = _turntable_prior(table, world, axes, calibration, cameras)
        if turntable_prior is not None:
            priors.append(turntable_prior)
            values.update(zip(turntable_prior.keys, turntable_prior.values, strict=True))
        else:
            axis_priors = _axis_priors(table, world, axes)
            priors += axis_priors
            known = {k for p in axis_priors for k in p.keys}
            # an axis given without an uncertainty is held, but for the pan axis of an
            # offset sweep of this run, which determines it
            held |= {k for k in axes if k not in known and not (k == PAN and
                                                                "offset" in computed)}
    for name in cameras:
        intrinsics = calibration.cameras.get(name)
        if intrinsics is None:
            raise InputError(say("the joint adjustment needs camera {camera}'s intrinsics",
                                 camera=name))
        address = intrinsics.address
        if intrinsics_key(name) in values:  # with the axes' prior
            continue
        if address in computed:
            values[intrinsics_key(name)] = Intrinsics.of(
                intrinsics.model, options.fix_principal_point, options.fix_aspect_ratio)
        else:
            block, prior = _given_intrinsics(intrinsics)
            values[intrinsics_key(name)] = block
            if prior is not None:
                priors.append(Prior.of(intrinsics_key(name), block, prior))
    placed = sorted({f.camera for f, _ in used if f.role != "intrinsics"})
    if world == REFERENCE:
        held |= _start_rig(values, priors, calibration, computed, placed)
    for key, axis in axes.items():
        values.setdefault(key, axis)
    if table is None and PAN in axes and "offset" not in computed:
        held.add(PAN)  # the offset sweep's axis, given: it has no uncertainty of its own
    observations: list[Observation] = []
    readings: list[str] = []
    clusters: dict[str, int] = {}
    main_mount = pose_key("main") if world == REFERENCE else None
    later = [(f, d) for f, d in used if f.role == "offset-verify"]
    for frame, detection in [(f, d) for f, d in used if f.role != "offset-verify"] + later:
        target = imageset.targets[frame.target]
        objects = target.object_points()[detection.ids]
        camera_model = values[intrinsics_key(frame.camera)].model
        seen = board_pose(camera_model, target, detection.ids, detection.points_px)
        links, cluster_name = _chain(frame, seen, values, readings, has_tilt, main_mount,
                                     world)
        cluster = clusters.setdefault(cluster_name, len(clusters))
        points = detection.points_px - (corrections or {}).get(frame.image, 0.0)
        noise = f"{intrinsics_key(frame.camera)} {target.kind} {frame.role}"
        observations.append(Observation(frame.image, intrinsics_key(frame.camera), objects,
                                        points, tuple(links), cluster, frame.role, noise,
                                        detection.sigma_scale))
    state = State.of(values, frozenset(held))
    return Assembled(JointProblem(observations, priors, readings), state, world, frames,
                     imageset, has_tilt)


def _chain(frame: Frame, seen: Pose, values: dict, readings: list[str], has_tilt: bool,
           main_mount: str | None, world: str) -> tuple[list, str]:
    """The links of one frame (its board's start set in `values` when new) and the name
    of its cluster. `seen`: the board in the camera by PnP."""
    cluster = f"shot {frame.shot}" if frame.shot is not None else f"image {frame.image}"
    moved = frame.role == "offset-verify"
    into = [] if frame.camera == world and not moved else [Seen(_mount(frame, main_mount))]
    camera_in_world = _camera_in_world(frame, values, main_mount)
    if frame.role == "intrinsics":
        key = f"board {frame.image}"
        values[key] = seen
        return [Placed(key)], cluster
    if frame.role in ("rig", "register"):
        key = f"board shot {frame.shot if frame.shot is not None else frame.image}"
        values.setdefault(key, seen.then(camera_in_world))
        return [Placed(key)] + into, cluster
    reading = readings_key(frame)
    if reading not in values:
        values[reading] = np.zeros(2 if has_tilt else 1)
        readings.append(reading)
    pan, tilt = frame.pan_deg or 0.0, frame.tilt_deg or 0.0
    motion = turntable_motion(values[PAN], values[TILT], pan, tilt) if has_tilt else \
        values[PAN].motion(pan)
    tilt_turn = has_tilt
    if frame.role in ("axis-pan", "axis-tilt"):
        values.setdefault(TURNTABLE_BOARD, seen.then(camera_in_world).then(motion.inverse()))
        links = [Placed(TURNTABLE_BOARD)]
        if tilt_turn:
            links.append(Turned(TILT, tilt, reading, 1))
        links.append(Turned(PAN, pan, reading, 0))
        return links + into, cluster
    if frame.role == "localize":
        key = f"target {frame.position}"
        cluster = f"position {frame.position}"
    else:
        key = f"board {frame.target}"
    if moved and MOVED_MAIN not in values:  # the new mount, from the static board
        values[MOVED_MAIN] = (seen.inverse().then(values[key]).then(motion.inverse())
                              if key in values else camera_in_world)
        camera_in_world = values[MOVED_MAIN]
    values.setdefault(key, seen.then(camera_in_world).then(motion))
    links = [Placed(key), Turned(PAN, pan, reading, 0, sign=-1.0)]
    if tilt_turn:
        links.append(Turned(TILT, tilt, reading, 1, sign=-1.0))
    return links + into, cluster


def _mount(frame: Frame, main_mount: str | None) -> str:
    if frame.camera != "main":
        return pose_key(frame.camera)
    return MOVED_MAIN if frame.role == "offset-verify" else main_mount


def _camera_in_world(frame: Frame, values: dict, main_mount: str | None) -> Pose:
    """The frame's camera (at pan = tilt = 0 for the main camera) in the world: its
    mount's current value, the first mount for a new one not yet started, the identity
    for the world's own camera."""
    if frame.camera == "main" and frame.role == "offset-verify" and MOVED_MAIN in values:
        return values[MOVED_MAIN]
    key = pose_key(frame.camera) if frame.camera != "main" else main_mount
    return values[key] if key is not None and key in values else Pose.identity()


def _start_axes(calibration: Calibration, world: str, turned: bool) -> dict[str, Axis]:
    """The axes in the world from the turntable section (carried from main into aux1 by
    the registration where needed), or the pan axis from the offset section's sweep (in
    main); none when no frame turns (`turned` false)."""
    if not turned:
        return {}
    table = calibration.turntable
    if table is not None:
        frame = next((f for f in (table.axes, table.in_reference)
                      if f is not None and f.frame == world), None)
        into = Pose.identity()
        if frame is None and world == REFERENCE and table.axes.frame == "main" and \
                calibration.registration is not None:
            frame, into = table.axes, calibration.registration.main.pose
        if frame is None:
            raise InputError(say("the turntable's axes are not known in {frame}: the joint "
                                 "adjustment cannot start from them", frame=world))
        out = {PAN: frame.pan.axis.moved(into)}
        if frame.tilt is not None:
            out[TILT] = frame.tilt.axis.moved(into)
        return out
    offset = calibration.offset
    if offset is not None and offset.figures.axis_in_camera is not None and world == "main":
        return {PAN: offset.figures.axis_in_camera}
    return {}


def _start_rig(values: dict, priors: list, calibration: Calibration, computed: set[str],
               cameras: list[str]) -> set[str]:
    """The poses in aux1 of the auxiliary cameras in `cameras` and the main camera's
    mount (whenever there is a registration): their starts in `values`, their priors when
    given; returns those given without an uncertainty."""
    rig = calibration.rig
    held = set()
    for name in cameras:
        if name in ("main", REFERENCE):
            continue
        if rig is None or name not in rig.cameras:
            raise InputError(say("the joint adjustment needs camera {camera}'s pose in aux1 (the "
                                 "rig)", camera=name))
        placed = rig.cameras[name]
        values[pose_key(name)] = placed.pose
        if rig.address not in computed:
            prior = _pose_prior(pose_key(name), placed.pose, placed.covariance)
            priors += prior
            held |= set() if prior else {pose_key(name)}
    registration = calibration.registration
    if "main" in cameras and registration is None:
        raise InputError(say("the joint adjustment needs the main camera's pose in aux1 (the "
                             "registration)"))
    if registration is not None:  # the axes in main hang on it, frames of main or not
        values[pose_key("main")] = registration.main.pose
        if registration.address not in computed:
            prior = _pose_prior(pose_key("main"), registration.main.pose,
                                registration.main.covariance)
            priors += prior
            held |= set() if prior else {pose_key("main")}
    return held


def _pose_prior(key: str, pose: Pose, covariance: np.ndarray | None) -> list[Prior]:
    """The prior of a pose given from elsewhere; none (the pose held) when its
    uncertainty is not known (None) or says nothing (zero)."""
    whitener = None if covariance is None else _whitener(covariance)
    return [] if whitener is None else [Prior.of(key, pose, whitener)]


def _whitener(covariance: np.ndarray) -> np.ndarray | None:
    """W with W^T W = covariance^-1; None for a covariance that says nothing (zero: the
    value held as known, as the adjustment then cannot weigh it)."""
    covariance = np.asarray(covariance, float)
    if not np.any(covariance):
        return None
    values, vectors = np.linalg.eigh(covariance)
    floor = max(values.max(), 1e-30) * 1e-12
    return (vectors / np.sqrt(np.maximum(values, floor))).T


def _given_intrinsics(intrinsics) -> tuple[Intrinsics, np.ndarray | None]:
    """A camera's intrinsics given from elsewhere: free with their covariance as a prior,
    or held (no free parameter) when they carry no uncertainty."""
    from core.calibration.cameras import DISTORTION_PARAMETERS

    model = intrinsics.model
    if intrinsics.covariance is not None:
        names = intrinsics.covariance.parameters
        free = tuple(f"d{DISTORTION_PARAMETERS.index(n)}" if n in DISTORTION_PARAMETERS
                     else n for n in names)
        return Intrinsics(model, free), _whitener(intrinsics.covariance.matrix)
    focal, centre = intrinsics.focal_std_px, intrinsics.principal_point_std_px
    if focal is None or centre is None:
        return Intrinsics(model, ()), None
    stds = [focal[0], focal[1], centre[0], centre[1]]
    free = ["fx", "fy", "cx", "cy"]
    if intrinsics.dist_coeffs_std is not None:
        stds += list(intrinsics.dist_coeffs_std)
        free += [f"d{k}" for k in range(len(intrinsics.dist_coeffs_std))]
    kept = [k for k, s in enumerate(stds) if s > 0]
    if not kept:
        return Intrinsics(model, ()), None
    return (Intrinsics(model, tuple(free[k] for k in kept)),
            np.diag([1.0 / stds[k] for k in kept]))


AXIS_PARTS = ("direction_e1", "direction_e2", "point_e1", "point_e2")


def _turntable_prior(table, world: str, axes: dict[str, Axis], calibration: Calibration,
                     cameras: list[str]) -> Prior | None:
    """The axes given from elsewhere with their joint covariance, and the main camera's
    intrinsics with them where it holds them (`core.pipeline.joint.axes_covariance`):
    one prior over those blocks. None when the section has no joint covariance or its
    axes are not in the world's frame."""
    from core.calibration.cameras import DISTORTION_PARAMETERS

    named = table.covariance
    if named is None or world != "main" or table.axes.frame != "main":
        return None
    keys, values, names = [], [], []
    for key, estimate in ((PAN, table.axes.pan), (TILT, table.axes.tilt)):
        if estimate is None or key not in axes:
            continue
        keys.append(key)
        values.append(estimate.axis)
        names += [f"{key.split()[1]}.{part}" for part in AXIS_PARTS]
    camera = [n.removeprefix("main.") for n in named.parameters if n.startswith("main.")]
    if camera and "main" in cameras and "main" in calibration.cameras:
        keys.append(intrinsics_key("main"))
        values.append(Intrinsics(calibration.cameras["main"].model, tuple(
            f"d{DISTORTION_PARAMETERS.index(n)}" if n in DISTORTION_PARAMETERS else n
            for n in camera)))
        names += [f"main.{n}" for n in camera]
    if not keys or any(n not in named.parameters for n in names):
        return None
    whitener = _whitener(named.block(names))
    return None if whitener is None else Prior(tuple(keys), tuple(values), whitener)


def _axis_priors(table, world: str, axes: dict[str, Axis]) -> list[Prior]:
    """The axes given from elsewhere, as priors of their one-sigma (the direction's and
    the position's spread evenly across the axis)."""
    frame = table.in_reference if world == REFERENCE else table.axes
    if frame is None or frame.frame != world:
        frame = table.axes
    out = []
    for key, estimate in ((PAN, frame.pan), (TILT, frame.tilt)):
        if estimate is None or key not in axes:
            continue
        direction, point = estimate.direction_std_deg, estimate.point_std_mm
        if not direction or not point:
            continue
        spread = np.array([np.radians(direction), np.radians(direction), point, point])
        out.append(Prior.of(key, axes[key], np.diag(np.sqrt(2.0) / spread)))
    return out

