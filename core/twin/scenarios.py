"""Synthetic image sets from the digital twin (`rotvis simulate`).

Each scenario plans its shots on a rig (the built-in one or the user's `rig.yaml`),
renders every frame in which a camera sees the whole target (never a frame with the
target partly outside the image), and writes into a folder: the images,
`imageset.yaml` (marked as simulated), `truth.yaml` (a calibration file of the true
values, plus the truth of every frame: `core.twin.truth`) and `rig.yaml` (the rig, to
copy and change). The same seed gives the same images.

Scenarios: intrinsics; offset (seed 000: the camera turns about the pan axis before a
static board); axes (seed 001: a board on the turntable, four auxiliary cameras, rig
and register shots, pan and tilt sweeps); localize (seed 001: a 7x7 circle grid all
around the rig, the turntable turned towards it); rig-and-axes (axes with intrinsics
frames for every camera); full (all of them in one set).
"""

from __future__ import annotations

import os
import shutil
import tempfile
import zlib
from collections.abc import Callable
from concurrent.futures import as_completed
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from core.calibration.document import save_calibration
from core.calibration.offset import OffsetFigures
from core.calibration.provenance import ImageSetRef
from core.errors import InputError
from core.files import (
    current_umask,
    dump_yaml,
    remove_leftovers,
    write_atomically,
    write_png,
)
from core.formats.imageset import CameraEntry, Frame, ImageSet, load_imageset
from core.geometry.kinematics import Pose, unit
from core.geometry.targets import Target
from core.jobs import Job, Progress
from core.numbers import sweep_angles
from core.twin.photographic import NO_EFFECTS, Effects, encode_jpeg
from core.twin.rig import (
    REGISTER_PLACES,
    Rig,
    TwinCamera,
    board_facing,
    check_image_size,
    default_rig,
    sees,
)
from core.twin.truth import TRUTH_FILE, TruthParts, truth_calibration

CALIBRATION_BOARD = Target("chessboard", (11, 8), 15.0)  # held by hand for intrinsics
REFERENCE = "aux1"


@dataclass(frozen=True)
class PlanChoices:
    """How many shots a scenario plans, where it may choose (`rotvis plan chain` searches
    over these; the defaults are seeds 000's and 001's procedures): each camera's
    intrinsics views (`intrinsics_views`, but for the cameras of `views_by_camera`,
    (name, views) pairs, which have their own); the rig shots' pan step (deg, every pan
    from -180 at tilts -10 and 10); the register shots' places (1 to the twin's 12); the
    axes' pan sweep's step (from -180 to 170) and tilt sweep's step (from -40 to 40); the
    offset sweep's step (from -10 to 10; `SimulationOptions.sweep_deg` sets both pan
    sweeps instead); and the shots of each localized position (each turned a degree or
    so from the last)."""

    intrinsics_views: int = 15
    views_by_camera: tuple[tuple[str, int], ...] = ()
    rig_pan_step_deg: float = 15.0
    register_places: int = 12
    pan_sweep_step_deg: float = 10.0
    tilt_sweep_step_deg: float = 5.0
    offset_sweep_step_deg: float = 1.0
    shots_per_position: int = 2

    def __post_init__(self):
        try:  # as a plan file gives them: a mapping or pairs, in any order
            pairs = dict(self.views_by_camera)
        except (TypeError, ValueError):
            raise ValueError(f"views_by_camera must map cameras to views, got "
                             f"{self.views_by_camera!r}") from None
        object.__setattr__(self, "views_by_camera", tuple(sorted(
            (str(camera), views) for camera, views in pairs.items())))
        whole = [(name, getattr(self, name)) for name in ("intrinsics_views", "register_places",
                                                            "shots_per_position")]
        for name, value in whole + [(f"views_by_camera.{c}", v) for c, v in pairs.items()]:
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ValueError(f"{name} must be a whole number from 1, got {value!r}")
        if self.register_places > len(REGISTER_PLACES):
            raise ValueError(f"the twin has {len(REGISTER_PLACES)} register places, not "
                             f"{self.register_places}")
        for name in ("rig_pan_step_deg", "pan_sweep_step_deg", "tilt_sweep_step_deg",
                     "offset_sweep_step_deg"):
            value = getattr(self, name)
            if not 0.05 <= value <= 90:
                raise ValueError(f"{name} must be from 0.05 to 90 degrees, got {value!r}")

    def views_of(self, camera: str) -> int:
        """The intrinsics views of `camera`."""
        return dict(self.views_by_camera).get(camera, self.intrinsics_views)

    def with_views(self, camera: str, views: int) -> PlanChoices:
        """These choices with `camera` taking `views` intrinsics views."""
        return replace(self, views_by_camera={**dict(self.views_by_camera), camera: views})

    # the readings (deg) of each kind of shot; the rig shots' are these pans at RIG_TILTS_DEG
    def rig_pans_deg(self) -> list[float]:
        return [float(pan) for pan in np.arange(-180.0, 180.0, self.rig_pan_step_deg)]

    def pan_sweep_deg(self) -> list[float]:  # at tilt 0
        return sweep_angles(-180.0, 170.0, self.pan_sweep_step_deg, "pan sweep",
                            MOST_SWEEP_FRAMES)

    def tilt_sweep_deg(self) -> list[float]:  # at pan 0
        step = self.tilt_sweep_step_deg
        return [float(tilt) for tilt in np.arange(-40.0, 40.0 + step / 2, step)]

    def offset_sweep_deg(self) -> list[float]:
        return sweep_angles(-10.0, 10.0, self.offset_sweep_step_deg, "offset sweep",
                            MOST_SWEEP_FRAMES)


RIG_TILTS_DEG = (-10.0, 10.0)
MOST_SWEEP_FRAMES = 3600  # a pan sweep's frames: one every 0.1 deg of a full turn


@dataclass(frozen=True)
class SimulationOptions:
    """What the user may change: image quality, the main sweep, the main camera's size,
    the plan's shots (`choices`).

    `effects`: the photographic effects of every render (`core.twin.photographic`; their
    print seed is the set's, one print a target); `jpeg_quality`: the images are JPEG
    files (.jpg) at this quality (1 to 100), else PNG (lossless)."""

    noise_std: float = 1.5  # grey levels (of 255)
    blur_sigma_px: float = 0.6
    exposure: float = 1.0  # light gain; above 1 the paper saturates
    vignetting: float = 0.0  # light lost at the image corners (0.3: 30 %)
    reading_noise_deg: float | None = None  # None: the rig's own
    sweep_deg: tuple[float, float, float] | None = None  # start, stop, step of the pan sweep
    image_size: tuple[int, int] | None = None  # of the main camera; None: the rig's
    workers: int | None = None
    effects: Effects = NO_EFFECTS
    jpeg_quality: int | None = None
    choices: PlanChoices = PlanChoices()

    def __post_init__(self):
        quality = self.jpeg_quality
        if quality is not None and (isinstance(quality, bool) or not isinstance(quality, int)
                                    or not 1 <= quality <= 100):
            raise ValueError(f"JPEG quality must be a whole number from 1 to 100, got "
                             f"{quality!r}")

    @property
    def record(self) -> dict:
        """How the images were made beyond the scenario and seed, for the image set's
        `simulated` record: the photographic effects that are on (empty when none)."""
        record = dict(self.effects.on)
        if self.jpeg_quality is not None:
            record["jpeg_quality"] = self.jpeg_quality
        return record

    @property
    def plan_record(self) -> dict:
        """The plan's choices that are not the defaults, for the image set's `simulated`
        record (empty when none)."""
        return {k: dict(v) if k == "views_by_camera" else v
                for k, v in asdict(self.choices).items() if v != getattr(PlanChoices(), k)}


@dataclass
class Shot:
    """One image to render: which camera sees which target where, and its truth."""

    frame: Frame
    board_in_camera: Pose
    truth: dict


@dataclass
class Plan:
    shots: list[Shot] = field(default_factory=list)
    truth: TruthParts = field(default_factory=TruthParts)
    targets: dict[str, Target] = field(default_factory=dict)
    counts: dict[tuple[str, str], int] = field(default_factory=dict)  # frames per camera, role
    next_shot: int = 0
    image_suffix: str = ".png"  # of the images' files: ".jpg" for JPEG

    def new_shot(self) -> int:
        self.next_shot += 1
        return self.next_shot - 1


@dataclass(frozen=True)
class Scenario:
    description: str
    plan: Callable[[Rig, SimulationOptions, np.random.Generator, Plan], None]


# --- planning ----------------------------------------------------------------------------

def _add(plan: Plan, rig: Rig, camera: str, target: str, board_in_world: Pose, role: str,
         readings: tuple[float, float] | None, true_angles: tuple[float, float],
         shot: int | None, extra: dict | None = None, tilt_in_frame: bool = True,
         board: Target | None = None) -> bool:
    """Add the frame if the camera sees the whole target; say whether it did.

    `board` is the target's description when it is not one of the rig's."""
    board = board or rig.targets[target].target
    pose = rig.board_in_camera(camera, board_in_world, *true_angles)
    if not sees(rig.cameras[camera].model, board, pose):
        return False
    index = plan.counts[(camera, role)] = plan.counts.get((camera, role), -1) + 1
    name = f"img/{role}_{camera}_{index:03d}{plan.image_suffix}"
    pan, tilt = readings if readings else (None, None)
    frame = Frame(image=name, camera=camera, target=target, role=role, shot=shot,
                  pan_deg=pan, tilt_deg=tilt if tilt_in_frame else None,
                  position=(extra or {}).get("position"))
    truth = {"image": name, "board_in_camera": pose.to_spec()}
    if readings:
        truth.update(true_pan_deg=true_angles[0], true_tilt_deg=true_angles[1])
    plan.shots.append(Shot(frame, pose, truth))
    plan.targets[target] = board
    return True


def _sweep(options: SimulationOptions, planned: list[float]) -> list[float]:
    """A pan sweep's readings (deg): the user's `sweep_deg` where given, else `planned`."""
    if options.sweep_deg is None:
        return planned
    return sweep_angles(*options.sweep_deg, "--sweep", MOST_SWEEP_FRAMES)


def _plan_intrinsics(rig: Rig, options, rng, plan: Plan, cameras=("main",)) -> None:
    from core.twin.poses import board_views

    for camera in cameras:
        for rotation, translation in board_views(rig.cameras[camera].model, CALIBRATION_BOARD,
                                                 options.choices.views_of(camera), rng):
            in_world = Pose(rotation, translation).then(rig.camera_in_world(camera))
            _add(plan, rig, camera, "cal", in_world, "intrinsics", None, (0.0, 0.0), None,
                 board=CALIBRATION_BOARD)


def _plan_offset(rig: Rig, options, rng, plan: Plan) -> None:
    """Seed 000: the main camera turns about the pan axis before the static board `wall`."""
    readings = _sweep(options, options.choices.offset_sweep_deg())
    wall = rig.board_in_world("wall")
    used = 0
    for pan in readings:
        true = rig.turntable.true_angles(float(pan), 0.0, rng)
        used += _add(plan, rig, "main", "wall", wall, "offset", (float(pan), 0.0), true,
                     plan.new_shot(), tilt_in_frame=False)
    if used < 2:
        raise InputError(f"the main camera sees the whole board 'wall' in {used} of the "
                         f"{len(readings)} frames of the sweep: at least 2 are needed")
    foot = rig.turntable.pan.foot(np.zeros(3))  # the optical centre is the world's origin
    _plan_offset_check(rig, rng, plan, foot, wall)
    n = rig.turntable.pan.direction
    x_perp, z_perp = (unit(v - (v @ n) * n) for v in (np.eye(3)[0], np.eye(3)[2]))
    centre = -foot
    distance = float(np.linalg.norm(foot))
    azimuth = float(np.degrees(np.arctan2(centre @ x_perp, centre @ z_perp)))
    plan.truth.offset = OffsetFigures(
        distance, azimuth, foot, (abs(distance * np.sin(np.radians(azimuth))),
                                  abs(distance * np.cos(np.radians(azimuth)))),
        axis_in_camera=rig.turntable.pan)  # the camera at zero is the world


ALIGNMENT_ERROR_MM = 0.05  # one sigma per axis: how well an operator follows the move


def _plan_offset_check(rig: Rig, rng, plan: Plan, move: np.ndarray, wall: Pose) -> None:
    """Seed 000's check after the move: the camera moved by `move` (its frame, mm), give or
    take ALIGNMENT_ERROR_MM, then 12 turns of 1 degree, -6 to 6 (role offset-verify)."""
    error = rng.normal(0.0, ALIGNMENT_ERROR_MM, 3)
    shift = Pose(np.eye(3), -(move + error))  # old world -> the moved camera's world
    table = rig.turntable
    moved = replace(rig, turntable=replace(table, pan=table.pan.moved(shift),
                                           tilt=table.tilt.moved(shift)))
    wall_moved = wall.then(shift)
    for pan in np.arange(-6.0, 6.5, 1.0):
        true = moved.turntable.true_angles(float(pan), 0.0, rng)
        _add(plan, moved, "main", "wall", wall_moved, "offset-verify", (float(pan), 0.0), true,
             plan.new_shot(), tilt_in_frame=False)
    plan.truth.after_move = {"distance_mm": moved.turntable.pan.distance_to(np.zeros(3)),
                             "alignment_error_mm": error}


def _plan_axes(rig: Rig, options, rng, plan: Plan) -> None:
    """Seed 001: the board on the turntable seen by the auxiliary cameras."""
    aux = [name for name in rig.cameras if name != "main"]
    if REFERENCE not in aux:
        raise InputError(f"the axes scenario needs auxiliary cameras, {REFERENCE} among them")
    seen = dict.fromkeys(aux, 0)
    # rig shots: the board turned to face between neighbours, seen by two cameras at once
    choices = options.choices
    for pan in choices.rig_pans_deg():
        for tilt in RIG_TILTS_DEG:
            true = rig.turntable.true_angles(pan, tilt, rng)
            board = rig.board_in_world("board", *true)
            pose = {c: rig.board_in_camera(c, board, *true) for c in aux}
            visible = [c for c in aux if sees(rig.cameras[c].model, rig.targets["board"].target,
                                              pose[c])]
            if len(visible) >= 2:
                shot = plan.new_shot()
                for c in visible:
                    _add(plan, rig, c, "board", board, "rig", None, true, shot)
    # register shots: the reference board moved to places that main and aux1 both see
    for place in range(1, choices.register_places + 1):
        placed = rig.register_place("ref", place, REFERENCE)
        shot = plan.new_shot()
        for c in ("main", REFERENCE):
            if not _add(plan, rig, c, "ref", placed, "register", None, (0.0, 0.0), shot):
                raise InputError(f"camera {c} does not see the reference board 'ref' of the "
                                 "register shots: move it or the camera in the rig description")
    # pan sweep at tilt 0, tilt sweep at pan 0
    for role, readings in (("axis-pan", [(p, 0.0) for p in _sweep(options,
                                                                   choices.pan_sweep_deg())]),
                           ("axis-tilt", [(0.0, t) for t in choices.tilt_sweep_deg()])):
        for reading in readings:
            true = rig.turntable.true_angles(*reading, rng)
            board = rig.board_in_world("board", *true)
            shot = plan.new_shot()
            for c in aux:
                seen[c] += _add(plan, rig, c, "board", board, role, reading, true, shot)
    blind = [c for c, n in seen.items() if n == 0]
    if blind:
        raise InputError(f"camera(s) {', '.join(blind)} never see the whole board 'board' "
                         "over the pan and tilt sweeps")
    reference = rig.camera_in_world(REFERENCE).inverse()  # world -> aux1
    plan.truth.main_in_reference = reference  # main at zero is the world
    plan.truth.aux_poses = {c: rig.camera_in_world(c).then(reference) for c in aux}
    plan.truth.turntable = True


def _plan_localize(rig: Rig, options, rng, plan: Plan) -> None:
    """Seed 001: the circle grid `dots` at twelve places all around, two frames each."""
    dots = rig.targets["dots"].target
    hub = rig.turntable.pan.foot(np.zeros(3))
    positions = {}
    for k in range(12):
        azimuth, elevation = np.radians(30.0 * k + 5.0), np.radians((-12.0, 8.0, 20.0)[k % 3])
        distance = (750.0, 1100.0, 1450.0)[k % 3]
        direction = np.array([np.sin(azimuth) * np.cos(elevation), -np.sin(elevation),
                              np.cos(azimuth) * np.cos(elevation)])
        centre = hub + distance * direction
        board = board_facing(dots, centre, hub)
        name = f"P{k + 1:02d}"
        pan, tilt = _point_at(rig, centre)
        seen = 0
        for nudge in _nudges(options.choices.shots_per_position):
            reading = (round(pan + nudge[0], 3), round(tilt + nudge[1], 3))
            true = rig.turntable.true_angles(*reading, rng)
            seen += _add(plan, rig, "main", "dots", board, "localize", reading, true,
                         plan.new_shot(), {"position": name})
        if not seen:
            raise InputError(f"the main camera never sees the whole target 'dots' at {name} "
                             f"({distance:.0f} mm away, turned to pan {pan:.1f}, tilt "
                             f"{tilt:.1f} deg): the target is outside its view or too small in it")
        positions[name] = centre
    plan.truth.positions = positions
    plan.truth.turntable = True


def _nudges(count: int) -> list[tuple[float, float]]:
    """The turns (pan, tilt deg) of a position's `count` shots from pointing at it: none,
    then (1, -0.7), then round a circle of a degree, 137.5 degrees apart."""
    out = [(0.0, 0.0), (1.0, -0.7)][:count]
    for k in range(2, count):
        angle = np.radians(137.5 * k)
        out.append((round(float(np.cos(angle)), 3), round(float(np.sin(angle)), 3)))
    return out


def _point_at(rig: Rig, point: np.ndarray) -> tuple[float, float]:
    """Readings that put `point` on the main camera's optical axis."""
    from scipy.optimize import least_squares

    def off_axis(angles):
        p = rig.camera_in_world("main", *angles).inverse().apply(point)
        return p[:2] / p[2]

    start = np.degrees([np.arctan2(-point[0], point[2]),
                        np.arctan2(-point[1], np.hypot(point[0], point[2]))])
    return tuple(float(a) for a in least_squares(off_axis, start).x)


def _plan_rig_and_axes(rig: Rig, options, rng, plan: Plan) -> None:
    _plan_intrinsics(rig, options, rng, plan, cameras=tuple(rig.cameras))
    _plan_axes(rig, options, rng, plan)


def _plan_full(rig: Rig, options, rng, plan: Plan) -> None:
    _plan_intrinsics(rig, options, rng, plan, cameras=tuple(rig.cameras))
    _plan_axes(rig, options, rng, plan)
    _plan_offset(rig, options, rng, plan)
    _plan_localize(rig, options, rng, plan)


SCENARIOS: dict[str, Scenario] = {
    "intrinsics": Scenario("the main camera sees a chessboard in 15 poses (Zhang's method)",
                           _plan_intrinsics),
    "offset": Scenario("seed 000: the main camera turns about the pan axis before a static "
                       "board", _plan_offset),
    "axes": Scenario("seed 001: a board on the turntable, four auxiliary cameras, rig and "
                     "register shots, pan and tilt sweeps", _plan_axes),
    "localize": Scenario("seed 001: a 7x7 circle grid at 12 places all around the rig",
                         _plan_localize),
    "rig-and-axes": Scenario("axes, with intrinsics frames for every camera: the whole of "
                             "seed 001's calibration in one set", _plan_rig_and_axes),
    "full": Scenario("all of the above in one image set, for rotvis batch", _plan_full),
}


# --- rendering and writing -----------------------------------------------------------------

def simulate(name: str, folder: str | os.PathLike, seed: int = 0,
             options: SimulationOptions = SimulationOptions(),
             rig: Rig | None = None) -> Job[Path]:
    """Write scenario `name` into `folder`, whole or not at all; returns the manifest path.

    The set is rendered into a hidden folder beside `folder` and swapped in at the end,
    so that an interruption (a cancel, Ctrl-C, a kill) leaves `folder` as it was (an
    interrupted run had left the images of two runs under one manifest). `folder` must
    not exist, be empty, or hold a simulated set, which the new one replaces as far as
    that set's own files go (its manifest, truth, rig and the images it names): every
    other file in it, beside the set or among its images, is kept, and a run that would
    write over one is refused before any work, naming them. A raw image set is never
    written over."""
    if name not in SCENARIOS:
        raise InputError(f"unknown scenario {name!r} (known: {', '.join(SCENARIOS)})")
    rig = adjusted_rig(rig or default_rig(), options)
    plan = Plan(image_suffix=".png" if options.jpeg_quality is None else ".jpg")
    SCENARIOS[name].plan(rig, options, np.random.default_rng(seed), plan)
    folder = Path(folder)
    _check_replaceable(folder, {s.frame.image for s in plan.shots})
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        remove_leftovers(folder.parent, f".{folder.name}.")
        work = Path(tempfile.mkdtemp(prefix=f".{folder.name}.{os.getpid()}.",
                                     dir=folder.parent))
        os.chmod(work, 0o777 & ~current_umask())  # as an ordinary folder, not mkdtemp's 0700
    except OSError as exc:
        raise InputError(f"cannot create the folder ({exc.strerror})", str(folder)) from None
    try:
        (work / "img").mkdir()
        yield from _render_all(work, rig, plan, seed, options)
        cameras = list(dict.fromkeys(s.frame.camera for s in plan.shots))
        write_atomically(work / "rig.yaml", dump_yaml(rig.to_document()))
        imageset = ImageSet(folder=work, targets=plan.targets,
                            cameras={c: CameraEntry() for c in cameras},
                            frames=[s.frame for s in plan.shots],
                            extra={"simulated": {"scenario": name, "seed": seed, **(
                                {"effects": options.record} if options.record else {}), **(
                                {"plan": options.plan_record} if options.plan_record else {})}})
        manifest = imageset.save()
        truth = truth_calibration(rig, cameras, plan.truth, REFERENCE,
                                  ImageSetRef(manifest.resolve(), imageset.sha256()),
                                  [s.truth for s in plan.shots], name, seed)
        save_calibration(work / TRUTH_FILE, truth)
        _swap_in(work, folder)
    except OSError as exc:  # a full disk: said of the file where it was to go
        shutil.rmtree(work, ignore_errors=True)
        if exc.filename and Path(exc.filename).is_relative_to(work):
            raise OSError(exc.errno, exc.strerror,
                          str(folder / Path(exc.filename).relative_to(work))) from None
        raise
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return folder / manifest.name


def _check_replaceable(folder: Path, images: set[str]) -> None:
    """InputError unless `folder` is absent, empty or a simulated set none of whose other
    files (`_others_files`) has the name of one of the new set's `images`."""
    if not folder.exists():
        return
    if not folder.is_dir():
        raise InputError("is a file, not a folder for the image set", str(folder))
    if not any(folder.iterdir()):
        return
    try:
        simulated = load_imageset(folder).simulated
    except InputError:
        simulated = False
    if not simulated:
        raise InputError("holds files that are not a simulated image set: a new set goes "
                         "into an empty folder or over a simulated one, never over anything "
                         "else", str(folder))
    taken = sorted(set(_others_files(folder)) & images)
    if taken:
        raise InputError(f"the new set's images would replace files that are not the "
                         f"simulated set's own: {', '.join(taken)}; move them away first",
                         str(folder))


SET_FILES = ("imageset.yaml", TRUTH_FILE, "rig.yaml")  # what simulate writes, besides images
IMAGES = "img"  # the folder of its images


def _others_files(folder: Path) -> list[str]:
    """The files under the simulated set's image folder in `folder` that its manifest
    does not name (put there by the user), relative to `folder` as a manifest names
    them."""
    own = {frame.image for frame in load_imageset(folder).frames}
    return [path.relative_to(folder).as_posix() for path in sorted((folder / IMAGES).rglob("*"))
            if not path.is_dir() and path.relative_to(folder).as_posix() not in own]


def _swap_in(work: Path, folder: Path) -> None:
    """Put the finished set `work` at `folder`; of the simulated set there, what it had
    written is removed and everything else (a calibration or report made from it, a
    file put among its images) is kept in the new folder (a calibration's provenance
    then says that its images changed). The old folder is put aside under a name no
    cleanup takes, so that an interruption part way loses nothing of it."""
    if not folder.exists():
        os.rename(work, folder)
        return
    others = _others_files(folder) if any(folder.iterdir()) else []  # an empty folder is no set
    old = folder.with_name(f".{folder.name}.replaced-{os.getpid()}")
    os.rename(folder, old)
    os.rename(work, folder)
    for entry in old.iterdir():
        if entry.name not in (*SET_FILES, IMAGES) and not (folder / entry.name).exists():
            os.rename(entry, folder / entry.name)
    for name in others:
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        os.rename(old / name, folder / name)
    shutil.rmtree(old, ignore_errors=True)


def adjusted_rig(rig: Rig, options: SimulationOptions) -> Rig:
    """The rig with the user's reading noise and main-camera image size."""
    if options.reading_noise_deg is not None:
        if options.reading_noise_deg < 0:
            raise InputError("the reading noise must not be negative")
        rig = replace(rig, turntable=replace(rig.turntable,
                                             reading_noise_deg=options.reading_noise_deg))
    if options.image_size:
        check_image_size(list(options.image_size), "--image-size")
        cameras = dict(rig.cameras)
        cameras["main"] = TwinCamera(rig.cameras["main"].model.resized(options.image_size))
        rig = replace(rig, cameras=cameras)
    return rig


RENDERER_SETUP_S, RENDER_S = 1.3, 0.16  # a camera's ray map, then each image (1.3 MP)
CHUNK = 8  # shots a task: progress after each


def _render_all(folder: Path, rig: Rig, plan: Plan, seed: int,
                options: SimulationOptions) -> Job[None]:
    """Render every shot on `options.workers` processes, a chunk of one camera's shots per
    task. Each process renders whole cameras where it can (preparing a camera's renderer
    costs as much as a dozen images): the cameras are shared out so that the processes'
    work is even (a camera with more than its share is split between processes)."""
    from contextlib import ExitStack

    from core.workers import worker_pool

    by_camera = {}
    for k, s in enumerate(plan.shots):
        by_camera.setdefault(s.frame.camera, []).append(
            (k, rig.cameras[s.frame.camera].model, plan.targets[s.frame.target],
             zlib.crc32(f"{seed}:{s.frame.target}".encode()), s.board_in_camera,
             str(folder / s.frame.image)))
    total, done = len(plan.shots), 0
    yield Progress("rendering", 0, total)
    workers = options.workers or os.cpu_count() or 1
    quality = (options.blur_sigma_px, options.noise_std, options.exposure, options.vignetting,
               seed, options.effects, options.jpeg_quality)
    if workers == 1 or total <= CHUNK:
        for shots in by_camera.values():
            for start in range(0, len(shots), CHUNK):
                done += _render_chunk(shots[start:start + CHUNK], quality)
                yield Progress("rendering", done, total)
        return
    groups = [group for group in _shared_out(list(by_camera.values()), workers) if group]
    with ExitStack() as stack:  # one single-process pool a group: its cameras stay there
        pools = [stack.enter_context(worker_pool(1)) for _ in groups]
        futures = [pool.submit(_render_chunk, group[start:start + CHUNK], quality)
                   for pool, group in zip(pools, groups, strict=True)
                   for start in range(0, len(group), CHUNK)]
        for future in as_completed(futures):  # an exception kills every pool's workers
            done += future.result()
            yield Progress("rendering", done, total)


def _shared_out(cameras: list[list], workers: int) -> list[list]:
    """The cameras' shots as `workers` groups of about equal work (longest first to the
    least loaded); a camera with more work than a group's share is split, each part
    paying its own renderer."""
    def cost(shots) -> float:
        return RENDERER_SETUP_S + RENDER_S * len(shots)

    share = sum(cost(shots) for shots in cameras) / workers
    parts = []
    for shots in cameras:
        pieces = max(1, min(workers, int(np.ceil(cost(shots) / share - 1e-9))))
        size = int(np.ceil(len(shots) / pieces))
        parts += [shots[k:k + size] for k in range(0, len(shots), size)]
    groups, loads = [[] for _ in range(workers)], [0.0] * workers
    for part in sorted(parts, key=cost, reverse=True):
        least = loads.index(min(loads))
        groups[least] += part
        loads[least] += cost(part)
    return groups


def _render_chunk(task: list, quality: tuple) -> int:
    """Render and write a task's shots; `quality`: blur, noise, exposure, vignetting, the
    set's seed, the effects and the JPEG quality (None: PNG). Each target's print seed
    comes with its shot (one print a target of the set)."""
    from core.twin.render import Renderer

    blur, noise, exposure, vignetting, seed, effects, jpeg_quality = quality
    for index, camera, target, print_seed, pose, path in task:
        rng = np.random.default_rng([seed, index])  # per image: the same in any order
        # a pool's task brings a fresh copy of the camera: its ray map is the process's
        # cached one (`core.twin.render._ray_map`, the costly part) for the same values
        renderer = Renderer(camera, supersample=3)
        image = renderer.render(target, pose.R, pose.t, blur_sigma_px=blur, noise_std=noise,
                                rng=rng, exposure=exposure, vignetting=vignetting,
                                effects=replace(effects, print_seed=print_seed))
        if jpeg_quality is None:
            write_png(path, image)
        else:
            write_atomically(path, encode_jpeg(image, jpeg_quality))
    return len(task)
