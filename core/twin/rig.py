"""The digital twin's rig: cameras, a two-axis turntable with its imperfections, targets.

The world frame is the main camera's frame at pan = tilt = 0 (`main` in FORMATS.md:
OpenCV axes, mm), so the twin's true axes are written in the frame the calibration
reports them in. The main camera rides on the tilt stage; auxiliary cameras stand
still in the room; a target stands in the room or is fixed on the tilt stage and
moves with it. At readings (α, β) a body on the tilt stage has moved by
M(α, β) = Rot(pan, α) ∘ Rot(tilt, β) (core.geometry.kinematics). The turntable's true angle
is its reading plus a fixed offset plus Gaussian reading noise.

A rig is described in YAML (`rig.yaml`, see `default_rig().to_document()`); poses are
given either as {R, t} (the body in the world) or as a look-at:
{position: [x, y, z], look_at: [x, y, z], up: [x, y, z]}: a camera at `position`
looking at `look_at`, or a board centred at `position` whose printed face looks at
`look_at`; `up` (default: the world's up, -y) keeps it upright.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace

import numpy as np

from core.calibration.cameras import camera_model_document, read_camera_model
from core.calibration.fields import Fields
from core.errors import InputError
from core.files import check_schema, plain, read_yaml
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis, Pose, turntable_motion, unit
from core.geometry.targets import Target
from core.messages import say
from core.numbers import checked_number

SCHEMA_VERSION = 1
WORLD_UP = np.array([0.0, -1.0, 0.0])  # OpenCV's y points down
MOUNTS = ("room", "turntable")
MAX_IMAGE_SIDE_PX = 20000
MIN_POINT_SPACING_PX = 6.0  # neighbouring points closer than this in an image: not detectable
# the detector finds the whole of the twin's chessboard up to about 72 deg from face-on (in
# seed 001's procedure: 151 boards found where 144 are within 70 deg, 159 within 75)
DETECTED_OBLIQUITY_DEG = 70.0
# The register shots' places of the static reference board (MATH.md 3.6: several, the
# board near both cameras and tilted): where it goes (mm, from its place in the rig) and
# where it faces (mm, from the point midway between the main camera and the reference
# camera). On the twin, the registration's error came to 0.10 mm and 0.0035 deg with
# three shots 0.7-0.9 m from main, 0.06 mm and 0.0018 deg with the first six of these,
# 0.01-0.035 mm and 0.0005-0.001 deg with all twelve: the detector's corners carry a
# small bias that changes with the board's pose, so poses of many kinds average it away.
REGISTER_PLACES = (((0, 0, -250), (0, 0, 0)), ((60, -30, -200), (-400, 150, 0)),
                   ((-40, -20, -100), (250, 250, 0)), ((0, -60, -150), (300, 0, 0)),
                   ((0, -60, -150), (-300, 0, 0)), ((0, -60, -100), (0, 300, 0)),
                   ((30, -40, -200), (0, -250, 0)), ((-50, -50, -180), (-200, 200, 0)),
                   ((50, 0, -150), (300, 250, 0)), ((-30, 10, -50), (-250, -250, 0)),
                   ((0, -30, -220), (350, -150, 0)), ((20, -40, -120), (-150, 350, 0)))


def look_at(position, target, up=WORLD_UP) -> Pose:
    """The pose in the world of a frame at `position` whose z axis points at `target`,
    x to the right and y down as seen along z (a camera's, or a board's seen from
    `target`, whose face is then seen from there)."""
    position, target, up = (np.asarray(v, float) for v in (position, target, up))
    z = target - position
    if np.linalg.norm(z) == 0:
        raise ValueError("position and look_at coincide")
    z /= np.linalg.norm(z)
    x = np.cross(-up, z)
    if np.linalg.norm(x) < 1e-9:
        raise ValueError("up is parallel to the line of sight")
    x /= np.linalg.norm(x)
    return Pose(np.column_stack([x, np.cross(z, x), z]), position)


def board_facing(target: Target, centre, viewer, up=WORLD_UP) -> Pose:
    """The pose in the world of `target` centred at `centre` with its face towards `viewer`."""
    frame = look_at(viewer, centre, up)  # a board faces a viewer with the viewer's axes
    middle = target.object_points().mean(axis=0)
    return Pose(frame.R, np.asarray(centre, float) - frame.R @ middle)


@dataclass(frozen=True, eq=False)
class Turntable:
    """Pan axis (fixed to the base) and tilt axis (at pan = 0), in the world frame."""

    pan: Axis
    tilt: Axis
    reading_noise_deg: float = 0.0
    reading_offset_deg: tuple[float, float] = (0.0, 0.0)  # pan, tilt: true = reading + this

    def motion(self, pan_deg: float, tilt_deg: float) -> Pose:
        return turntable_motion(self.pan, self.tilt, pan_deg, tilt_deg)

    def true_angles(self, pan_reading: float, tilt_reading: float,
                    rng: np.random.Generator) -> tuple[float, float]:
        noise = rng.normal(0.0, self.reading_noise_deg, 2) if self.reading_noise_deg else (0, 0)
        return (pan_reading + self.reading_offset_deg[0] + float(noise[0]),
                tilt_reading + self.reading_offset_deg[1] + float(noise[1]))


@dataclass(frozen=True, eq=False)
class TwinCamera:
    model: CameraModel
    pose_in_world: Pose | None = None  # None: on the tilt stage (the main camera)


@dataclass(frozen=True, eq=False)
class TwinTarget:
    target: Target
    mount: str  # room or turntable
    pose_in_world: Pose  # the board in the world (for the turntable: at zero readings)


@dataclass(frozen=True, eq=False)
class Rig:
    cameras: dict[str, TwinCamera]
    turntable: Turntable
    targets: dict[str, TwinTarget] = field(default_factory=dict)

    def camera_in_world(self, camera: str, pan_deg: float = 0.0, tilt_deg: float = 0.0) -> Pose:
        """The camera in the world (x_world = R x_camera + t) at the given true angles."""
        pose = self.cameras[camera].pose_in_world
        return self.turntable.motion(pan_deg, tilt_deg) if pose is None else pose

    def with_main_camera_moved(self, shift_mm) -> Rig:
        """The rig once the main camera has moved by `shift_mm` (3,) along its own axes on
        a stage under it, written in the twin's world as it then is: the moved camera at
        zero readings (the axes, the auxiliary cameras and the targets shift the other
        way)."""
        to_new = Pose(np.eye(3), -np.asarray(shift_mm, float))
        table = replace(self.turntable, pan=self.turntable.pan.moved(to_new),
                        tilt=self.turntable.tilt.moved(to_new))
        cameras = {name: camera if camera.pose_in_world is None
                   else replace(camera, pose_in_world=camera.pose_in_world.then(to_new))
                   for name, camera in self.cameras.items()}
        targets = {name: replace(placed, pose_in_world=placed.pose_in_world.then(to_new))
                   for name, placed in self.targets.items()}
        return Rig(cameras, table, targets)

    def register_place(self, target: str, place: int, reference: str = "aux1") -> Pose:
        """Where in the world the static `target` stands at register place `place` (1 to
        len(REGISTER_PLACES)): moved from its place in the rig by that place's offset,
        facing the point midway between the main camera (at zero readings: the world's
        origin) and `reference`, leant by that place's lean."""
        if not 1 <= place <= len(REGISTER_PLACES):
            raise InputError(f"the twin has register places 1 to {len(REGISTER_PLACES)}, "
                             f"not {place}")
        placed = self.targets[target]
        offset, lean = REGISTER_PLACES[place - 1]
        centre = placed.pose_in_world.apply(placed.target.object_points().mean(axis=0))
        viewer = 0.5 * self.camera_in_world(reference).t
        return board_facing(placed.target, centre + offset, viewer + lean)

    def with_target_at(self, target: str, pose_in_world: Pose) -> Rig:
        """The rig with the static `target` moved to `pose_in_world` (as a person moves a
        board between two shots)."""
        return replace(self, targets={**self.targets, target: replace(
            self.targets[target], pose_in_world=pose_in_world)})

    def board_in_world(self, target: str, pan_deg: float = 0.0, tilt_deg: float = 0.0) -> Pose:
        placed = self.targets[target]
        if placed.mount == "turntable":
            return placed.pose_in_world.then(self.turntable.motion(pan_deg, tilt_deg))
        return placed.pose_in_world

    def board_in_camera(self, camera: str, board_in_world: Pose, pan_deg: float = 0.0,
                        tilt_deg: float = 0.0) -> Pose:
        """The board in the camera: x_camera = R @ x_board + t."""
        return board_in_world.then(self.camera_in_world(camera, pan_deg, tilt_deg).inverse())

    def detects(self, camera: str, target: str, pan_deg: float = 0.0,
                tilt_deg: float = 0.0) -> bool:
        """Whether the detector will find the whole `target` in `camera`'s render at the
        turntable's angles (deg), predicted by projection without rendering (`sees`, up
        to DETECTED_OBLIQUITY_DEG from face-on)."""
        pose = self.board_in_camera(camera, self.board_in_world(target, pan_deg, tilt_deg),
                                    pan_deg, tilt_deg)
        return sees(self.cameras[camera].model, self.targets[target].target, pose,
                    max_obliquity_deg=DETECTED_OBLIQUITY_DEG)

    def to_document(self) -> dict:
        cameras = {}
        for name, cam in self.cameras.items():
            entry = plain(camera_model_document(cam.model))
            if cam.pose_in_world is not None:
                entry["pose"] = cam.pose_in_world.to_spec()
            cameras[name] = entry
        targets = {name: {**t.target.to_spec(), "mount": t.mount,
                          "pose": t.pose_in_world.to_spec()} for name, t in self.targets.items()}
        table = self.turntable
        return {"rotvis_rig": SCHEMA_VERSION,
                "cameras": cameras,
                "turntable": {"pan": table.pan.to_spec(), "tilt": table.tilt.to_spec(),
                              "reading_noise_deg": table.reading_noise_deg,
                              "reading_offset_deg": list(table.reading_offset_deg)},
                "targets": targets}


def sees(camera: CameraModel, target: Target, board_in_camera: Pose,
         margin_px: float | None = None, max_obliquity_deg: float = 60.0) -> bool:
    """Whether the camera sees the whole target, face on enough to detect it.

    Every point (and, for dots, the whole dot) lies inside the image with a margin
    (default 2 % of the width), in front of the camera, with the printed face towards
    it, no more than `max_obliquity_deg` from face-on along the line of sight, and
    neighbouring points at least MIN_POINT_SPACING_PX apart.
    """
    points = board_in_camera.apply(target.object_points())
    if np.any(points[:, 2] <= 1.0):
        return False
    normal = board_in_camera.R[:, 2]  # the face is seen when the board's z points away
    centre = points.mean(axis=0)
    cosine = normal @ centre / np.linalg.norm(centre)
    if cosine < np.cos(np.radians(max_obliquity_deg)):
        return False
    width, height = camera.image_size
    margin = 0.02 * width if margin_px is None else margin_px
    if target.kind in ("circles", "acircles"):
        margin += 0.5 * target.dot_diameter_mm * camera.camera_matrix[0, 0] / points[:, 2].min()
    uv = camera.project(points)
    if not np.all((uv >= margin) & (uv <= [width - 1 - margin, height - 1 - margin])):
        return False
    cols = target.pattern_size[0]
    along_rows = np.linalg.norm(np.diff(uv.reshape(-1, cols, 2), axis=1), axis=2)
    return bool(along_rows.min() >= MIN_POINT_SPACING_PX)  # else too small to detect


# --- reading a rig description ------------------------------------------------------------

def load_rig(path: str | os.PathLike) -> Rig:
    """Read and validate a rig description; every error names the entry."""
    where = str(path)
    doc = check_schema(read_yaml(path), "rotvis_rig", SCHEMA_VERSION, path,
                       say("rig description"))
    return rig_from_document(doc, where)


def rig_from_document(doc: dict, where: str = "rig") -> Rig:
    cameras_spec = doc.get("cameras")
    if not isinstance(cameras_spec, dict) or "main" not in cameras_spec:
        raise InputError("'cameras' must name the cameras, the main one among them", where)
    cameras = {}
    for name, spec in cameras_spec.items():
        place = f"{where}: cameras.{name}"
        if not isinstance(spec, dict):
            raise InputError("a camera must be a mapping", place)
        check_image_size(spec.get("image_size"), place)
        model = read_camera_model(Fields(spec, place))
        pose = None
        if name != "main":
            if "pose" not in spec:
                raise InputError("an auxiliary camera needs a pose in the world", place)
            pose = _pose(spec["pose"], f"{place}.pose")
        elif "pose" in spec:
            raise InputError("the main camera rides the turntable: it has no pose of its own "
                             "(the world frame is the main camera at pan = tilt = 0)", place)
        cameras[str(name)] = TwinCamera(model, pose)
    table = doc.get("turntable")
    if not isinstance(table, dict):
        raise InputError("'turntable' must give the pan and tilt axes", where)
    noise = checked_number(table.get("reading_noise_deg", 0.0),
                           f"{where}: turntable.reading_noise_deg", 0.0, 180.0)
    offset = table.get("reading_offset_deg", [0.0, 0.0])
    offset = _vector(offset, 2, f"{where}: turntable.reading_offset_deg")
    turntable = Turntable(_axis(table.get("pan"), f"{where}: turntable.pan"),
                          _axis(table.get("tilt"), f"{where}: turntable.tilt"),
                          float(noise), (float(offset[0]), float(offset[1])))
    targets = {}
    for name, spec in (doc.get("targets") or {}).items():
        place = f"{where}: targets.{name}"
        if not isinstance(spec, dict):
            raise InputError("a target must be a mapping", place)
        target = Target.from_spec({k: v for k, v in spec.items() if k not in ("mount", "pose")},
                                  place)
        mount = spec.get("mount", "room")
        if mount not in MOUNTS:
            raise InputError(f"mount must be one of {', '.join(MOUNTS)}, got {mount!r}", place)
        if "pose" not in spec:
            raise InputError("a target needs a pose in the world", place)
        targets[str(name)] = TwinTarget(target, mount, _pose(spec["pose"], f"{place}.pose",
                                                             target))
    return Rig(cameras, turntable, targets)


def check_image_size(size: object, place: str) -> None:
    """Raise InputError unless `size` is [width, height] of a possible image (px)."""
    if (not isinstance(size, list | tuple) or len(size) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in size)
            or min(size) < 16 or max(size) > MAX_IMAGE_SIDE_PX):
        raise InputError(f"impossible image size {size!r}: two integers [width, height] from "
                         f"16 to {MAX_IMAGE_SIDE_PX} px", place)


def _vector(value: object, size: int, place: str) -> np.ndarray:
    try:
        v = np.asarray(value, float)
    except (TypeError, ValueError):
        v = np.zeros(0)
    if v.shape != (size,) or not np.all(np.isfinite(v)):
        raise InputError(f"expected {size} numbers, got {value!r}", place)
    return v


def _axis(spec: object, place: str) -> Axis:
    if not isinstance(spec, dict):
        raise InputError("an axis needs a direction and a point", place)
    direction = _vector(spec.get("direction"), 3, f"{place}.direction")
    norm = float(np.linalg.norm(direction))
    if norm == 0:
        raise InputError("the direction is zero", f"{place}.direction")
    if abs(norm - 1) > 1e-6:
        raise InputError(f"the direction is not a unit vector (its norm is {norm:.6g})",
                         f"{place}.direction")
    return Axis(direction, _vector(spec.get("point"), 3, f"{place}.point"))


def _pose(spec: object, place: str, target: Target | None = None) -> Pose:
    if not isinstance(spec, dict):
        raise InputError("a pose is {R, t} or {position, look_at, up}", place)
    if "R" in spec:
        rotation = np.asarray(spec.get("R"), float)
        if rotation.shape != (3, 3) or not np.allclose(rotation @ rotation.T, np.eye(3),
                                                        atol=1e-6) \
                or np.linalg.det(rotation) < 0:
            raise InputError("R must be a 3x3 rotation matrix", place)
        return Pose(rotation, _vector(spec.get("t"), 3, f"{place}.t"))
    position = _vector(spec.get("position"), 3, f"{place}.position")
    aim = _vector(spec.get("look_at"), 3, f"{place}.look_at")
    up = _vector(spec.get("up", WORLD_UP.tolist()), 3, f"{place}.up")
    try:
        return board_facing(target, position, aim, up) if target else look_at(position, aim, up)
    except ValueError as exc:
        raise InputError(str(exc), place) from None


# --- the built-in rig ---------------------------------------------------------------------

def default_rig() -> Rig:
    """The simulated rig that the application and `rotvis simulate` use by default.

    The main camera is seed 000's (f = 1763 px, 1224 x 1025) with its optical centre
    82 mm from the pan axis at azimuth 19° (seed 000's Table 7 and eq. 13); the tilt
    axis is 0.2° from perpendicular to pan and misses it by 2 mm; readings carry
    0.003° of noise. Four auxiliary cameras stand on a ring of 1 m around a board
    fixed on the tilt stage 250 mm above the camera (seed 001); aux1 stands behind the
    main camera, so that it also sees the space in front of it (the register shots).
    """
    main = CameraModel(np.array([[1763.25, 0, 629.74], [0, 1764.13, 489.04], [0, 0, 1]]),
                       np.array([-0.0476, 0.2805, -0.0015, 0.0016, 0.0]), (1224, 1025))
    pan = Axis(unit([0.0008, -1.0, 0.0012]), [-26.56, 0.0, -77.60])
    tilt = Axis(unit([1.0, 0.0035, -0.0020]), [0.0, 25.0, -75.6])
    board = Target("chessboard", (11, 8), 25.0)
    centre = np.array([-26.56, -250.0, -77.60])
    cameras = {"main": TwinCamera(main)}
    for k, (azimuth, f, k1) in enumerate([(180, 1500, -0.08), (90, 1480, -0.07),
                                          (0, 1520, -0.09), (270, 1490, -0.075)], start=1):
        a = np.radians(azimuth)
        position = centre + 1000.0 * np.array([np.sin(a), 0.0, np.cos(a)])
        model = CameraModel(np.array([[f, 0, 639.5 + k], [0, f, 511.5 - k], [0, 0, 1]]),
                            np.array([k1, 0.12, 0.0004, -0.0003, 0.0]), (1280, 1024))
        cameras[f"aux{k}"] = TwinCamera(model, look_at(position, centre))
    aux1 = cameras["aux1"].pose_in_world.t
    targets = {
        "board": TwinTarget(board, "turntable", board_facing(board, centre, aux1)),
        "wall": TwinTarget(Target("chessboard", (11, 8), 15.0), "room",
                           board_facing(Target("chessboard", (11, 8), 15.0), [0, 0, 850],
                                        [0, 0, 0])),
        "ref": TwinTarget(board, "room", board_facing(board, [0, 60, 800], aux1 / 2)),
        "dots": TwinTarget(Target("circles", (7, 7), 15.0, diameter_mm=7.5), "room",
                           board_facing(Target("circles", (7, 7), 15.0, diameter_mm=7.5),
                                        [0, 0, 900], [0, 0, 0])),
    }
    return Rig(cameras, Turntable(pan, tilt, reading_noise_deg=0.003), targets)
