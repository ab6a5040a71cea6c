"""Where the auxiliary cameras stand (seed 001): their poses in the reference camera,
and the main camera's, from shots of a board seen by several cameras at once.

A `rig` shot is one instant at which two or more auxiliary cameras see the board; a
`register` shot one at which the main camera (at pan = tilt = 0) and the reference
camera see a static board. Poses start from a chain (PnP in each camera; neighbours
joined through the shots they share, as seed 001 does) and are then refined jointly,
every corner of every view at once: a chain accumulates error, a joint fit does not.
The joint fit's covariance (cluster-robust: one image's corner errors may be
correlated, `core.geometry.covariance`) gives each pose's uncertainty.

Frames: every pose is a camera in the reference (x_reference = R x_camera + t, mm),
the reference camera being aux1; the board of each shot has its own pose in it.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from core.errors import DegenerateGeometry, InputError
from core.geometry.camera import CameraModel
from core.geometry.covariance import held_covariance, robust_covariance
from core.geometry.estimates import CameraPose
from core.geometry.kinematics import Pose
from core.geometry.pnp import board_pose
from core.geometry.rotations import left_jacobian, skew
from core.geometry.targets import Target
from core.messages import say
from core.procedures.checkpoints import Checkpoint, checked
from core.procedures.noise import redundancy
from core.procedures.trust_region import SPARSE_STEP_TOLERANCES


@dataclass(frozen=True, eq=False)
class BoardView:
    """One camera's detection of the board in one shot."""

    shot: int
    camera: str
    image: str
    ids: np.ndarray
    points_px: np.ndarray


@dataclass(frozen=True, eq=False)
class RigPoses:
    reference: str
    cameras: dict[str, CameraPose]  # every camera but the reference
    chained: dict[str, Pose]  # the chain's start, for comparison
    rms_px: float
    shots: int


def chain(views: list[BoardView], models: dict[str, CameraModel], target: Target,
          reference: str) -> tuple[dict[str, Pose], dict[int, Pose]]:
    """Camera poses in the reference by joining neighbours through shared shots, and each
    shot's board pose; raises InputError naming the cameras that cannot be joined."""
    in_camera = {(v.shot, v.camera): board_pose(models[v.camera], target, v.ids, v.points_px)
                 for v in views}
    by_shot = defaultdict(list)
    for v in views:
        by_shot[v.shot].append(v.camera)
    known = {reference: Pose.identity()}
    boards: dict[int, Pose] = {}
    changed = True
    while changed:
        changed = False
        for shot, cameras in sorted(by_shot.items()):
            seen = [c for c in cameras if c in known]
            if not seen:
                continue
            board = in_camera[(shot, seen[0])].then(known[seen[0]])  # board_in_reference
            boards.setdefault(shot, board)
            for camera in cameras:
                if camera not in known:  # camera_in_reference: camera_in_board, then that
                    known[camera] = in_camera[(shot, camera)].inverse().then(board)
                    changed = True
    lonely = sorted({v.camera for v in views} - set(known))
    if lonely:
        raise InputError(say("camera(s) {cameras} share no shot with {reference} or a camera "
                             "joined to it: the rig cannot be joined",
                             cameras=", ".join(lonely), reference=reference))
    return known, boards


def fit_poses(views: list[BoardView], models: dict[str, CameraModel], target: Target,
              fixed: dict[str, Pose], start: dict[str, Pose], boards: dict[int, Pose],
              spreads: dict[str, list[CameraModel]] | None = None,
              checkpoint: Checkpoint | None = None) -> tuple[dict[str, CameraPose], float]:
    """Jointly refine the poses in `start` (cameras not in `fixed`) and every shot's board
    pose, minimising the reprojection error of every corner of every view.

    `spreads` (camera: the camera moved by one sigma in each of its intrinsic unknowns,
    `core.calibration.cameras.CameraIntrinsics.spread`) carries the intrinsics' uncertainty into the
    poses'. `checkpoint` is passed before every evaluation (`core.procedures.checkpoints`)."""
    from scipy import sparse
    from scipy.optimize import least_squares

    free = sorted(c for c in start if c not in fixed)
    shots = sorted(boards)
    column = {("camera", c): 6 * k for k, c in enumerate(free)}
    column.update({("board", s): 6 * (len(free) + k) for k, s in enumerate(shots)})
    rows = np.cumsum([0] + [2 * len(v.ids) for v in views])

    def poses(p, v) -> tuple[Pose, Pose]:
        """The view's camera and board poses in the reference at p."""
        board = boards[v.shot].perturbed(p[column[("board", v.shot)]:][:6])
        if ("camera", v.camera) not in column:
            return fixed[v.camera], board
        return start[v.camera].perturbed(p[column[("camera", v.camera)]:][:6]), board

    def residuals(p, models=models):
        out = []
        for v in views:
            camera, board = poses(p, v)
            in_camera = board.then(camera.inverse())
            uv = models[v.camera].project(in_camera.apply(target.object_points()[v.ids]))
            out.append((uv - v.points_px).ravel())
        return np.concatenate(out)

    def jacobian(p):
        """d residuals / d p (scipy.sparse CSR), analytic: x_camera = Rc^T (Rb X + tb - tc),
        each pose R = Rod(r) R0, t = t0 + d, through SO(3)'s left Jacobian."""
        parts, indices = [], []
        for v in views:
            camera, board = poses(p, v)
            placed = board.apply(target.object_points()[v.ids])  # in the reference
            _, d_uv = models[v.camera].project_with_derivative((placed - camera.t) @ camera.R)
            facing = d_uv @ camera.R.T  # d uv / d placed (N, 2, 3)
            at = column[("board", v.shot)]
            blocks = [-facing @ skew(placed - board.t) @ left_jacobian(p[at:at + 3]), facing]
            columns = [np.arange(at, at + 6)]
            if ("camera", v.camera) in column:
                at = column[("camera", v.camera)]
                blocks += [facing @ skew(placed - camera.t) @ left_jacobian(p[at:at + 3]),
                           -facing]
                columns.append(np.arange(at, at + 6))
            parts.append(np.concatenate(blocks, axis=2).reshape(2 * len(v.ids), -1))
            indices.append(np.tile(np.concatenate(columns), 2 * len(v.ids)))
        widths = np.repeat([part.shape[1] for part in parts], [part.shape[0] for part in parts])
        starts = np.concatenate([[0], np.cumsum(widths)])
        return sparse.csr_matrix((np.concatenate([part.ravel() for part in parts]),
                                  np.concatenate(indices), starts), shape=(rows[-1], p0.size))

    p0 = np.zeros(6 * (len(free) + len(shots)))
    fit = least_squares(checked(residuals, checkpoint), p0, jac=checked(jacobian, checkpoint),
                        method="trf", x_scale="jac", tr_options=SPARSE_STEP_TOLERANCES)
    dof = redundancy(fit.fun.size, p0.size)  # the corners alone determine every unknown
    if dof <= 0:
        raise DegenerateGeometry("too few corners to fit the poses")
    sigma = np.sqrt(float(fit.fun @ fit.fun) / dof)  # px: the residuals' own spread
    views_of_rows = np.repeat(np.arange(len(views)), [2 * len(v.ids) for v in views])
    covariance = robust_covariance(fit.jac / sigma, fit.fun / sigma, views_of_rows)
    used = {v.camera for v in views}
    changes = [(residuals(fit.x, {**models, name: moved}) - fit.fun) / sigma
               for name, variants in (spreads or {}).items() if name in used
               for moved in variants]
    if changes:
        covariance = covariance + held_covariance(fit.jac / sigma, changes)
    result = {}
    for camera in free:
        k = column[("camera", camera)]
        mine = np.concatenate([fit.fun[r0:r1] for v, r0, r1 in
                               zip(views, rows[:-1], rows[1:], strict=True)
                               if v.camera == camera])
        result[camera] = CameraPose(
            start[camera].perturbed(fit.x[k:k + 6]), covariance[k:k + 6, k:k + 6],
            float(np.sqrt(np.mean(mine**2) * 2)), sum(v.camera == camera for v in views))
    return result, float(np.sqrt(np.mean(fit.fun**2) * 2))


def fit_rig(views: list[BoardView], models: dict[str, CameraModel], target: Target,
            reference: str, spreads: dict[str, list[CameraModel]] | None = None,
            checkpoint: Checkpoint | None = None) -> RigPoses:
    """The auxiliary cameras' poses in `reference`: the chain, then the joint fit
    (`spreads` and `checkpoint`: as `fit_poses` takes them)."""
    if reference not in {v.camera for v in views}:
        raise InputError(say("the reference camera {reference} is in no rig shot",
                             reference=reference))
    chained, boards = chain(views, models, target, reference)
    refined, rms = fit_poses(views, models, target, {reference: Pose.identity()}, chained,
                             boards, spreads, checkpoint)
    return RigPoses(reference, refined, {c: p for c, p in chained.items() if c != reference},
                    rms, len(boards))


def register(views: list[BoardView], models: dict[str, CameraModel], target: Target,
             rig: dict[str, Pose], camera: str = "main",
             spreads: dict[str, list[CameraModel]] | None = None,
             checkpoint: Checkpoint | None = None) -> CameraPose:
    """The main camera's pose in the reference from `register` shots, the other cameras'
    poses (`rig`, the reference's among them) held fixed (`spreads` and `checkpoint`: as
    `fit_poses` takes them)."""
    shots_with = {v.shot for v in views if v.camera == camera}
    usable = [v for v in views if v.shot in shots_with and (v.camera == camera
                                                            or v.camera in rig)]
    if not any(v.camera != camera for v in usable):
        raise InputError(say("no register shot shows the board to {camera} and a placed camera "
                             "at the same time", camera=camera))
    in_camera = {(v.shot, v.camera): board_pose(models[v.camera], target, v.ids, v.points_px)
                 for v in usable}
    boards = {}
    for v in usable:
        if v.camera != camera:
            boards.setdefault(v.shot, in_camera[(v.shot, v.camera)].then(rig[v.camera]))
    first = next(s for s in sorted(boards) if (s, camera) in in_camera)
    start = {camera: in_camera[(first, camera)].inverse().then(boards[first])}
    usable = [v for v in usable if v.shot in boards]
    refined, _ = fit_poses(usable, models, target, rig, start, boards, spreads, checkpoint)
    return refined[camera]


def rotation_error_deg(a: Pose, b: Pose) -> float:
    """The angle of the rotation between two poses' orientations (deg)."""
    cosine = (np.trace(a.R.T @ b.R) - 1) / 2
    return float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0))))
