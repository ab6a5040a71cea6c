"""Acquisition sequences: turn the turntable, wait, take every camera's image, and write
the image set after every frame, so that an interruption leaves a valid set that the
next run resumes (`rotvis acquire`).

A sequence file (YAML):

    rotvis_sequence: 1
    turntable: {driver: pi-gcs, port: /dev/ttyUSB0, axes: {pan: "1", tilt: "2"}}
    settle_s: 0.2                       # after on-target, before the images
    targets: {wall: {type: chessboard, grid: [11, 8], spacing_mm: 15}}
    cameras:                            # backend: opencv (source), replay, pylon, twin
      main: {backend: twin, target: wall}  # (core.acquisition.hardware: each one's keys)
    shots:                              # angles: a number or {from, to, step} (deg)
      - {role: offset, target: wall, cameras: [main], pan_deg: {from: -10, to: 10, step: 1}}
    alignment:                          # for rotvis align (core.procedures.alignment), optional
      stage: {driver: pi-gcs, port: /dev/ttyUSB1, axes: {x: "1", z: "2"}, signs: {z: -1}}
      camera: main
      target: wall
      pan_deg: {from: -10, to: 10, step: 2}
      tolerance_mm: 0.1
      max_steps: 5

The file is the rig's configuration too: which controller axes are pan and tilt, which
stage axes move the camera along its own x and z.

Every shot's readings are the turntable's read back after the move, not the ones
asked for; every camera of a shot is triggered at that reading (`take_shot`), and the
camera's own timestamp and frame counter, where it has them, go into the frame. Images
are `img/<role>_<camera>_<shot>.png`; a rerun skips every shot whose images the
manifest already lists.

`axes_procedure` builds seed 001's procedure on the turntable (rig shots, the register
shot, pan and tilt sweeps) as a sequence; `acquire_per_target` takes a sequence whose
cameras depend on the target they watch (the twin's), one camera per camera and target.
"""

from __future__ import annotations

import itertools
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from core.acquisition.capture import Camera, take_shot
from core.acquisition.hardware import CAMERA_BACKENDS, check_camera
from core.acquisition.motion import check_within_limits
from core.errors import InputError
from core.files import check_schema, dump_yaml, read_yaml, write_atomically, write_png
from core.formats.imageset import ROLES, CameraEntry, Frame, ImageSet, load_imageset
from core.geometry.targets import Target
from core.jobs import Job, Progress
from core.messages import say
from core.numbers import checked_number, sweep_angles

SCHEMA_VERSION = 1
SEQUENCE_BACKENDS = (*CAMERA_BACKENDS, "replay")  # and the cameras of a saved image set


@dataclass(frozen=True)
class PlannedShot:
    """One instant: every camera of `cameras` takes an image at these readings (deg).
    `place`: for a target that stands in the room and is moved by hand between shots
    (the register shots' reference board), which of its places (1, 2, ...) this shot
    takes it at; None where it stays put."""

    index: int
    role: str
    target: str
    cameras: tuple[str, ...]
    pan_deg: float
    tilt_deg: float
    position: str | None = None
    place: int | None = None

    def image(self, camera: str) -> str:
        return f"img/{self.role}_{camera}_{self.index:04d}.png"


@dataclass(frozen=True)
class AlignmentPlan:
    """What `rotvis align` does: the stage (driver, port, axes from the camera's x, y, z
    to the stage's, signs), the camera and target it watches, the sweep, the goal."""

    stage: dict
    camera: str
    target: str
    angles_deg: list[float]
    tolerance_mm: float
    max_steps: int


@dataclass(frozen=True)
class Sequence:
    turntable: dict  # driver, port, axes {pan: id, tilt: id}
    cameras: dict[str, dict]  # name: backend options
    targets: dict[str, Target]
    shots: list[PlannedShot]
    settle_s: float = 0.2
    alignment: AlignmentPlan | None = None


def load_sequence(path: str | os.PathLike) -> Sequence:
    """Read and check a sequence file; InputError naming the place of any mistake."""
    path = Path(path)
    doc = check_schema(read_yaml(path), "rotvis_sequence", SCHEMA_VERSION, path,
                       say("sequence"))
    where = str(path)
    table = doc.get("turntable")
    if not isinstance(table, dict) or "driver" not in table:
        raise InputError(say("turntable: needs a driver (and a port, and its axes)"), where)
    axes = table.get("axes", {"pan": "pan", "tilt": "tilt"})
    if not isinstance(axes, dict) or "pan" not in axes:
        raise InputError(say("turntable.axes: map pan (and tilt) to the controller's axes"),
                         where)
    cameras = doc.get("cameras")
    if not isinstance(cameras, dict) or not cameras:
        raise InputError(say("cameras: name at least one camera and its backend"), where)
    cameras = {str(name): check_camera(spec, f"{where}: cameras.{name}", SEQUENCE_BACKENDS)
               for name, spec in cameras.items()}
    targets = {name: Target.from_spec(spec, f"{where}: targets.{name}")
               for name, spec in (doc.get("targets") or {}).items()}
    shots: list[PlannedShot] = []
    for k, spec in enumerate(doc.get("shots") or []):
        place = f"{where}: shots[{k}]"
        if not isinstance(spec, dict):
            raise InputError(say("a shot is a mapping (role, target, cameras, pan_deg, ...)"),
                             place)
        role, target = spec.get("role"), spec.get("target")
        if role not in ROLES:
            raise InputError(say("role {role!r} is not one of {roles}", role=role,
                                 roles=", ".join(ROLES)), place)
        if target not in targets:
            raise InputError(say("target {target!r} is not among the targets", target=target),
                             place)
        names = tuple(spec.get("cameras") or cameras)
        unknown = [c for c in names if c not in cameras]
        if unknown:
            raise InputError(say("camera(s) {cameras} not among the cameras",
                                 cameras=", ".join(unknown)), place)
        pans = _angles(spec.get("pan_deg", 0.0), f"{place}.pan_deg")
        tilts = _angles(spec.get("tilt_deg", 0.0), f"{place}.tilt_deg")
        if "tilt" not in axes and any(tilts):
            raise InputError(say("a tilt angle, but the turntable has no tilt axis"), place)
        if len(shots) + len(pans) * len(tilts) > MOST_SHOTS:
            raise InputError(say("more than {most} shots in the sequence: days of acquisition "
                                 "(larger steps?)", most=MOST_SHOTS), place)
        board_place = (None if spec.get("place") is None else checked_number(
            spec["place"], f"{place}.place", 1, MOST_SHOTS, whole=True))
        for pan, tilt in itertools.product(pans, tilts):
            shots.append(PlannedShot(len(shots), role, target, names, pan, tilt,
                                     spec.get("position"), board_place))
    alignment = _alignment(doc.get("alignment"), cameras, targets, f"{where}: alignment")
    if not shots and alignment is None:
        raise InputError(say("shots: the sequence takes no images"), where)
    settle = checked_number(doc.get("settle_s", 0.2), f"{where}: settle_s", 0.0, MOST_SETTLE_S)
    return Sequence({**table, "axes": axes}, cameras, targets, shots, settle, alignment)


def sequence_document(sequence: Sequence) -> dict:
    """The sequence as its file says it (a shot an entry, in order; `load_sequence` reads
    it back), for a sequence made by rotvis (a plan's: `core.planning.scenario`). An
    alignment is not written."""
    shots = []
    for shot in sequence.shots:
        entry = {"role": shot.role, "target": shot.target, "cameras": list(shot.cameras),
                 "pan_deg": shot.pan_deg}
        if "tilt" in sequence.turntable.get("axes", {}):
            entry["tilt_deg"] = shot.tilt_deg
        for key in ("position", "place"):
            if getattr(shot, key) is not None:
                entry[key] = getattr(shot, key)
        shots.append(entry)
    return {"rotvis_sequence": SCHEMA_VERSION, "turntable": dict(sequence.turntable),
            "settle_s": sequence.settle_s,
            "targets": {name: t.to_spec() for name, t in sequence.targets.items()},
            "cameras": {name: dict(spec) for name, spec in sequence.cameras.items()},
            "shots": shots}


def save_sequence(path: str | os.PathLike, sequence: Sequence) -> None:
    """Write the sequence file (`sequence_document`), whole or not at all."""
    write_atomically(Path(path), dump_yaml(sequence_document(sequence)))

def _alignment(spec, cameras: dict, targets: dict, where: str) -> AlignmentPlan | None:
    if spec is None:
        return None
    if not isinstance(spec, dict):
        raise InputError(say("a mapping: stage, camera, target, pan_deg, tolerance_mm"), where)
    stage = spec.get("stage")
    if not isinstance(stage, dict) or "driver" not in stage or not isinstance(
            stage.get("axes"), dict) or not set(stage["axes"]) <= {"x", "y", "z"}:
        raise InputError(say("stage: a driver, its port, and axes from the camera's x, y, z to "
                             "the stage's"), where)
    camera, target = spec.get("camera"), spec.get("target")
    if camera not in cameras:
        raise InputError(say("camera {camera!r} is not among the cameras", camera=camera),
                         where)
    if target not in targets:
        raise InputError(say("target {target!r} is not among the targets", target=target),
                         where)
    tolerance = checked_number(spec.get("tolerance_mm", 0.1), f"{where}.tolerance_mm",
                               above=0.0)
    steps = checked_number(spec.get("max_steps", 5), f"{where}.max_steps", 1, MOST_SHOTS,
                           whole=True)
    angles = _angles(spec.get("pan_deg", {"from": -10, "to": 10, "step": 2}),
                     f"{where}.pan_deg")
    return AlignmentPlan(stage, camera, target, angles, tolerance, steps)


def pan_sweep(role: str, target_name: str, target: Target, camera: str, camera_spec: dict,
              angles_deg: list[float], turntable: dict, settle_s: float = 0.0) -> Sequence:
    """A sequence of one camera's pan sweep before one target, tilt at 0 (what the
    offset procedure takes)."""
    shots = [PlannedShot(k, role, target_name, (camera,), float(pan), 0.0)
             for k, pan in enumerate(angles_deg)]
    return Sequence(turntable, {camera: camera_spec}, {target_name: target}, shots, settle_s)


MOST_SHOTS = 10000  # shots of a sequence, angles in one {from, to, step}: days of acquisition
MOST_SETTLE_S = 3600.0  # a settle time longer than an hour is no settle time


def _angles(spec, where: str) -> list[float]:
    if isinstance(spec, int | float) and not isinstance(spec, bool):
        return [checked_number(spec, where)]
    if isinstance(spec, dict) and {"from", "to", "step"} <= set(spec):
        try:
            start, stop, step = (float(spec[k]) for k in ("from", "to", "step"))
        except (TypeError, ValueError):
            raise InputError(say("from, to and step must be numbers of degrees"), where) from None
        return sweep_angles(start, stop, step, where, MOST_SHOTS)
    raise InputError(say("an angle is a number or {{from, to, step}} in degrees"), where)


AUX_CAMERAS = ("aux1", "aux2", "aux3", "aux4")


def angle_range(start_deg: float, stop_deg: float, step_deg: float) -> list[float]:
    """start, start + step, ... up to stop included (deg), as a sequence file writes
    {from, to, step}."""
    return _angles({"from": start_deg, "to": stop_deg, "step": step_deg}, "angles")


# seed 001's procedure on the turntable (as the twin's scenario plans it, core.twin.scenarios)
RIG_PAN_DEG = tuple(angle_range(-180.0, 165.0, 15.0))
RIG_TILT_DEG = (-10.0, 10.0)
PAN_SWEEP_DEG = tuple(angle_range(-180.0, 170.0, 10.0))  # at tilt 0
TILT_SWEEP_DEG = tuple(angle_range(-40.0, 40.0, 5.0))  # at pan 0
REGISTER_SHOTS = 12  # the reference board at as many places (MATH.md 3.6: several, tilted)


def axes_procedure(turntable: dict, board: Target, reference: Target,
                   rig_pan_deg=RIG_PAN_DEG, rig_tilt_deg=RIG_TILT_DEG,
                   pan_sweep_deg=PAN_SWEEP_DEG, tilt_sweep_deg=TILT_SWEEP_DEG,
                   register_deg: tuple[float, float] = (0.0, 0.0),
                   register_shots: int = REGISTER_SHOTS,
                   cameras: dict[str, dict] | None = None, aux=AUX_CAMERAS,
                   main: str = "main", settle_s: float = 0.2,
                   sees: Callable[[str, str, float, float, int | None], bool] | None = None
                   ) -> Sequence:
    """Seed 001's procedure on the turntable as one sequence, in this order:

    - rig shots (role ``rig``, target ``board``, the board on the turntable): every pan
      of `rig_pan_deg` at every tilt of `rig_tilt_deg`, all auxiliary cameras `aux`;
    - `register_shots` register shots (``register``, target ``ref``, the static reference
      board, moved by hand to its next place before each: places 1, 2, ...) by `main`
      and the reference camera ``aux[0]``, at `register_deg` (pan, tilt; the
      registration's frame is the main camera there, so pan = tilt = 0);
    - the pan sweep (``axis-pan``) at tilt 0 and the tilt sweep (``axis-tilt``) at pan 0,
      all auxiliary cameras.

    Without `sees`, every camera takes every shot of its step: which of them sees the
    whole board at an angle is not known before on a real rig, and the steps leave out,
    with a warning each, the frames in which the board is not found (`core.pipeline`).
    `sees(camera, target, pan_deg, tilt_deg, place)` tells it where it is known (the twin's
    projection: `devices.rig_devices.RigDevices.sees`): a shot is then taken by the
    cameras that see its board only, a rig shot where two or more do (it links them), a
    sweep's where one does; the register shot's two cameras must both see the reference
    board at the shot's place (a place where they do not is left out). On the twin,
    every camera at every shot lost the board in 255 of 406 images; one register shot
    left the axes in the main camera's frame at ±0.016 deg and ±0.19 mm, the twin's
    twelve places at ±0.0003 deg and ±0.006 mm.
    `turntable`: the hardware configuration's entry (driver, port, axes {pan, tilt: the
    controller's names}); `cameras`: backend options by name, kept in the sequence;
    angles in degrees."""
    axes = turntable.get("axes") or {}
    if "pan" not in axes or "tilt" not in axes:
        raise InputError(say("the axes procedure turns pan and tilt: the turntable needs both "
                             "axes (turntable.axes: pan, tilt)"))
    if not aux:
        raise InputError(say("the axes procedure needs the auxiliary cameras"))
    steps = {"rig pans": rig_pan_deg, "rig tilts": rig_tilt_deg, "pan sweep": pan_sweep_deg,
             "tilt sweep": tilt_sweep_deg}
    empty = [name for name, angles in steps.items() if len(angles) == 0]
    if empty:
        raise InputError(say("no angles for the {steps}", steps=", ".join(empty)))
    if register_shots < 1:
        raise InputError(say("the axes procedure takes at least one register shot"))
    aux = tuple(aux)
    register = (main, aux[0])
    planned = ([("rig", "board", aux, pan, tilt, None, 2) for pan in rig_pan_deg
                for tilt in rig_tilt_deg]
               + [("register", "ref", register, *register_deg, place, 2)
                  for place in range(1, register_shots + 1)]
               + [("axis-pan", "board", aux, pan, 0.0, None, 1) for pan in pan_sweep_deg]
               + [("axis-tilt", "board", aux, 0.0, tilt, None, 1) for tilt in tilt_sweep_deg])
    shots = []
    for role, target, names, pan, tilt, place, fewest in planned:
        if sees is not None:
            names = tuple(c for c in names if sees(c, target, float(pan), float(tilt), place))
        if len(names) >= fewest:
            shots.append(PlannedShot(len(shots), role, target, names, float(pan), float(tilt),
                                     place=place))
    if not any(shot.role == "register" for shot in shots):
        raise InputError(say("{main} and {reference} do not both see the whole reference "
                             "board at any of its places of the register shots: move the "
                             "board until they do", main=main, reference=aux[0]))
    specs = cameras or {}
    return Sequence(dict(turntable), {name: dict(specs.get(name, {})) for name in (main, *aux)},
                    {"board": board, "ref": reference}, shots, settle_s)


PlaceTarget = Callable[[PlannedShot], None]


def place_request(shot: PlannedShot, sequence: Sequence) -> str:
    """What the operator is asked before `shot`: to move its static target to its next
    place, and how that place should differ (MATH.md 3.6: the registration averages
    the corners' pose-dependent bias away over poses of many kinds)."""
    places = max(s.place or 0 for s in sequence.shots if s.target == shot.target)
    return say("Move the board {target!r} to its place {place} of {places}: wholly in view "
               "of {cameras}, at another distance and tilt than before, and leave it still",
               target=shot.target, place=shot.place, places=places,
               cameras=", ".join(shot.cameras))


def acquire(sequence: Sequence, folder: str | os.PathLike, turntable, cameras: dict,
            simulated: bool = False, place_target: PlaceTarget | None = None) -> Job[Path]:
    """Take the sequence's shots into the image set in `folder` (resuming it); returns the
    manifest's path. `turntable`: a `core.acquisition.motion.MotionController`; `cameras`: name to
    `core.acquisition.capture.Camera`. Before the first shot of each `PlannedShot.place`
    of a target, and before the turntable turns, `place_target(shot)` has the target put
    there (asks the operator and waits, or moves the twin's board); a sequence with
    places and no `place_target` is refused before anything moves."""
    folder = Path(folder)
    (folder / "img").mkdir(parents=True, exist_ok=True)
    manifest = folder / "imageset.yaml"
    if manifest.exists():
        imageset = load_imageset(manifest)
    else:
        imageset = ImageSet(folder, dict(sequence.targets),
                            {name: CameraEntry() for name in sequence.cameras})
    if simulated:
        imageset.extra["simulated"] = {"acquired": "from the digital twin"}
    _check_same_sequence(imageset, sequence, folder)
    listed = {f.image for f in imageset.frames}
    todo = [s for s in sequence.shots if not all(s.image(c) in listed for c in s.cameras)]
    axes = sequence.turntable["axes"]
    for name in ("pan", "tilt"):
        if name in axes:
            check_within_limits(turntable, axes[name], [getattr(s, f"{name}_deg") for s in todo])
    _check_someone_places(todo, place_target, folder)
    done = len(sequence.shots) - len(todo)
    yield Progress("acquiring", done, len(sequence.shots))
    where: dict[str, int] = {}  # target: the place it was put at
    for shot in todo:
        if shot.place is not None and where.get(shot.target) != shot.place:
            place_target(shot)
            where[shot.target] = shot.place
        turntable.move_to(axes["pan"], shot.pan_deg)
        if "tilt" in axes:
            turntable.move_to(axes["tilt"], shot.tilt_deg)
        time.sleep(sequence.settle_s)
        pan = turntable.position(axes["pan"])
        tilt = turntable.position(axes["tilt"]) if "tilt" in axes else 0.0
        grabs = take_shot({name: cameras[name] for name in shot.cameras})
        for name, grab in grabs.items():
            write_png(folder / shot.image(name), grab.image)
            imageset.frames = [f for f in imageset.frames if f.image != shot.image(name)]
            imageset.frames.append(Frame(shot.image(name), name, shot.target, shot.role,
                                         shot.index, round(pan, 6), round(tilt, 6),
                                         shot.position, grab.camera_timestamp_ns,
                                         grab.frame_counter))
        imageset.save()  # whole or not at all, after every shot
        done += 1
        yield Progress("acquiring", done, len(sequence.shots), shot.image(shot.cameras[0]))
    return manifest


def _check_someone_places(shots: list[PlannedShot], place_target: PlaceTarget | None,
                          folder: Path) -> None:
    """InputError when a shot takes a target at a place and nobody is there to put it."""
    placed = [s for s in shots if s.place is not None]
    if placed and place_target is None:
        raise InputError(say("shot {shot} takes the target {target!r} at its place {place}, "
                             "and nobody is there to move it", shot=placed[0].index,
                             target=placed[0].target, place=placed[0].place), str(folder))


SAME_READING_DEG = 0.05  # a shot taken again reads back within this of the first time


def _check_same_sequence(imageset: ImageSet, sequence: Sequence, folder: Path) -> None:
    """InputError when a shot the set already holds was taken otherwise than the sequence
    now says (another angle, target, role or position): a rerun would keep the old
    shots as if they were the new ones."""
    frames = {f.image: f for f in imageset.frames}
    changed = []
    for shot in sequence.shots:
        for camera in shot.cameras:
            frame = frames.get(shot.image(camera))
            if frame is None:
                continue
            now = (shot.role, shot.target, shot.position)
            then = (frame.role, frame.target, frame.position)
            moved = [f"{axis} {taken:g} deg there, {planned:g} now"
                     for axis, taken, planned in (("pan", frame.pan_deg, shot.pan_deg),
                                                  ("tilt", frame.tilt_deg, shot.tilt_deg))
                     if taken is not None and abs(taken - planned) > SAME_READING_DEG]
            if now != then or moved:
                changed.append(f"{shot.image(camera)}: " + ("; ".join(moved) if moved else
                               f"{'/'.join(map(str, then))} there, {'/'.join(map(str, now))}"
                               " now"))
    if changed:
        more = say(" and {count} more", count=len(changed) - 1) if len(changed) > 1 else ""
        raise InputError(say("the sequence changed since this set was taken ({change}{more}): "
                             "acquire into a new folder (the images taken stay as they "
                             "are)", change=changed[0], more=more), str(folder))


def acquire_per_target(sequence: Sequence, folder: str | os.PathLike, turntable,
                       camera_for: Callable[[str, str], Camera],
                       simulated: bool = False,
                       place_target: PlaceTarget | None = None) -> Job[Path]:
    """`acquire` for cameras that depend on the target they watch (the twin's render one
    target each): each run of consecutive shots of one target is acquired with
    `camera_for(name, target)` (asked once per camera and target), into the one image
    set, resuming as `acquire` does (`place_target` as there); progress counts the whole
    sequence's shots."""
    folder = Path(folder)
    _check_someone_places(sequence.shots, place_target, folder)
    manifest = folder / "imageset.yaml"
    opened: dict[tuple[str, str], Camera] = {}
    total, before = len(sequence.shots), 0
    for target, run in itertools.groupby(sequence.shots, key=lambda shot: shot.target):
        run = list(run)
        cameras = {}
        for name in dict.fromkeys(c for shot in run for c in shot.cameras):
            if (name, target) not in opened:
                opened[(name, target)] = camera_for(name, target)
            cameras[name] = opened[(name, target)]
        job = acquire(replace(sequence, shots=run), folder, turntable, cameras, simulated,
                      place_target)
        try:
            while True:
                try:
                    progress = next(job)
                except StopIteration as stop:
                    manifest = stop.value
                    break
                yield replace(progress, done=before + progress.done, total=total)
        finally:
            job.close()
        before += len(run)
    return manifest
