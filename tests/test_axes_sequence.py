"""Seed 001's procedure on the turntable as an acquisition sequence: its shots (counts,
roles, targets, cameras, angles, in order), fewer angles through its parameters, what it
refuses; and `acquire_per_target` taking each target's shots with that target's cameras
into one image set, the reference board moved to each of its places before its register
shot, progress over the whole, resumed after a stop."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from core.acquisition.capture import Grab
from core.acquisition.motion import AxisLimits
from core.acquisition.sequences import (
    PAN_SWEEP_DEG,
    RIG_PAN_DEG,
    TILT_SWEEP_DEG,
    acquire_per_target,
    angle_range,
    axes_procedure,
)
from core.errors import InputError
from core.formats.imageset import load_imageset
from core.geometry.targets import Target
from core.jobs import run_job

TURNTABLE = {"driver": "pi-gcs", "port": "/dev/ttyUSB0", "axes": {"pan": "1", "tilt": "2"}}
BOARD = Target("chessboard", (11, 8), 25.0)
REF = Target("chessboard", (9, 6), 20.0)
AUX = ("aux1", "aux2", "aux3", "aux4")


def test_seed_001s_procedure_by_default():
    sequence = axes_procedure(TURNTABLE, BOARD, REF)
    shots = sequence.shots
    assert Counter(s.role for s in shots) == {"rig": 48, "register": 12, "axis-pan": 36,
                                              "axis-tilt": 17}
    # in the order of the procedure: rig shots, the register shots, the pan, the tilt sweep
    roles = [s.role for s in shots]
    assert roles == sorted(roles, key=["rig", "register", "axis-pan", "axis-tilt"].index)
    assert [s.index for s in shots] == list(range(len(shots)))
    assert len({s.image(c) for s in shots for c in s.cameras}) == 48 * 4 + 24 + 36 * 4 + 17 * 4

    rig = [s for s in shots if s.role == "rig"]
    assert sorted({s.pan_deg for s in rig}) == list(np.arange(-180.0, 166.0, 15.0))
    assert {s.tilt_deg for s in rig} == {-10.0, 10.0}
    assert {(s.pan_deg, s.tilt_deg) for s in rig} == {(p, t) for p in RIG_PAN_DEG
                                                      for t in (-10.0, 10.0)}
    assert all(s.target == "board" and s.cameras == AUX for s in rig)

    register = [s for s in shots if s.role == "register"]
    assert {(s.target, s.cameras, s.pan_deg, s.tilt_deg) for s in register} == {
        ("ref", ("main", "aux1"), 0.0, 0.0)}
    assert [s.place for s in register] == list(range(1, 13))  # the board moved between
    assert all(s.place is None for s in shots if s.role != "register")

    pan = [s for s in shots if s.role == "axis-pan"]
    assert [s.pan_deg for s in pan] == [float(a) for a in range(-180, 171, 10)]
    assert {s.tilt_deg for s in pan} == {0.0}
    tilt = [s for s in shots if s.role == "axis-tilt"]
    assert [s.tilt_deg for s in tilt] == [float(a) for a in range(-40, 41, 5)]
    assert {s.pan_deg for s in tilt} == {0.0}
    assert all(s.target == "board" and s.cameras == AUX for s in pan + tilt)
    assert list(PAN_SWEEP_DEG) == [s.pan_deg for s in pan]
    assert list(TILT_SWEEP_DEG) == [s.tilt_deg for s in tilt]

    assert sequence.turntable == TURNTABLE and sequence.turntable is not TURNTABLE
    assert sequence.targets == {"board": BOARD, "ref": REF}
    assert list(sequence.cameras) == ["main", *AUX]
    assert sequence.settle_s == 0.2 and sequence.alignment is None


def test_fewer_angles_other_cameras_and_their_options():
    sequence = axes_procedure(
        TURNTABLE, BOARD, REF, rig_pan_deg=[-45.0, 45.0], rig_tilt_deg=[-10.0],
        pan_sweep_deg=angle_range(-90, 90, 45), tilt_sweep_deg=[-20.0, 20.0],
        register_deg=(1.5, -2.0), register_shots=1,
        cameras={"main": {"backend": "opencv", "source": "0"},
                                           "aux1": {"backend": "twin"}, "spare": {}},
        aux=("aux1", "aux2"), settle_s=0.0)
    assert [(s.role, s.pan_deg, s.tilt_deg) for s in sequence.shots] == [
        ("rig", -45.0, -10.0), ("rig", 45.0, -10.0), ("register", 1.5, -2.0),
        ("axis-pan", -90.0, 0.0), ("axis-pan", -45.0, 0.0), ("axis-pan", 0.0, 0.0),
        ("axis-pan", 45.0, 0.0), ("axis-pan", 90.0, 0.0),
        ("axis-tilt", 0.0, -20.0), ("axis-tilt", 0.0, 20.0)]
    assert sequence.shots[2].cameras == ("main", "aux1")  # the reference: the first aux
    assert sequence.cameras == {"main": {"backend": "opencv", "source": "0"},
                                "aux1": {"backend": "twin"}, "aux2": {}}
    assert sequence.settle_s == 0.0


def test_what_the_procedure_refuses():
    with pytest.raises(InputError, match="needs both axes"):
        axes_procedure({"driver": "grbl", "port": "x", "axes": {"pan": "X"}}, BOARD, REF)
    with pytest.raises(InputError, match="no angles for the pan sweep, tilt sweep"):
        axes_procedure(TURNTABLE, BOARD, REF, pan_sweep_deg=[], tilt_sweep_deg=())
    with pytest.raises(InputError, match="auxiliary cameras"):
        axes_procedure(TURNTABLE, BOARD, REF, aux=())
    with pytest.raises(InputError, match="at least one register shot"):
        axes_procedure(TURNTABLE, BOARD, REF, register_shots=0)
    with pytest.raises(InputError, match="main and aux1 do not both see the whole reference "
                                         "board at any of its places"):
        axes_procedure(TURNTABLE, BOARD, REF, sees=lambda camera, target, pan, tilt, place:
                       target == "board" or camera == "main")
    with pytest.raises(InputError, match="positive step"):
        angle_range(10, 0, 5)
    with pytest.raises(InputError, match="positive step"):
        angle_range(0, float("inf"), 5)
    with pytest.raises(InputError, match="20000001 angles from -10 to 10 deg in steps of 1e-06"):
        angle_range(-10, 10, 1e-6)  # it ended in "Unable to allocate 149 GiB"


class FakeTurntable:
    """Moves at once; says where it is."""

    def __init__(self):
        self.at = {"1": 0.0, "2": 0.0}
        self.moves = 0

    def move_to(self, axis, value, wait=True, timeout_s=60.0):
        self.at[axis] = float(value)
        self.moves += 1
        return self.at[axis]

    def position(self, axis):
        return self.at[axis]

    def limits(self, axis):
        return AxisLimits(-360.0, 360.0, "deg")


class FakeCamera:
    """A camera watching one target: its images are grey levels of its own."""

    def __init__(self, name, target, level, turntable, log):
        self.name, self.target, self.level = f"fake {name} on {target}", target, level
        self.turntable, self.log = turntable, log

    def grab(self):
        self.log.append((self.name, self.turntable.position("1"),
                         self.turntable.position("2")))
        return Grab(np.full((16, 20), self.level, np.uint8), 0.0)


def _cameras(turntable, log, asked):
    def camera_for(name, target):
        asked.append((name, target))
        return FakeCamera(name, target, len(asked) * 10, turntable, log)

    return camera_for


def _placer(turntable, log):
    """The operator: moves the board before the shot (logged with the turntable's moves
    so far), then answers."""
    def place(shot):
        log.append(("placed", shot.target, shot.place, turntable.moves))
    return place


def test_each_target_taken_by_its_own_cameras_into_one_set(tmp_path):
    import cv2

    sequence = axes_procedure(TURNTABLE, BOARD, REF, rig_pan_deg=[-45.0, 45.0],
                              rig_tilt_deg=[10.0], pan_sweep_deg=[0.0, 30.0],
                              tilt_sweep_deg=[20.0], register_shots=2, settle_s=0.0)
    turntable, log, asked = FakeTurntable(), [], []
    progress = []
    job = acquire_per_target(sequence, tmp_path / "set", turntable,
                             _cameras(turntable, log, asked), True, _placer(turntable, log))
    manifest = run_job(job, progress.append)
    # the board placed before each register shot, before the turntable turned for it
    placed = [entry for entry in log if entry[0] == "placed"]
    assert placed == [("placed", "ref", 1, 4), ("placed", "ref", 2, 6)]
    assert log.index(placed[0]) == 8 and log.index(placed[1]) == 11  # after 8 rig images
    log[:] = [entry for entry in log if entry[0] != "placed"]
    # one camera per camera and target, asked for when its first shot comes
    assert asked == [("aux1", "board"), ("aux2", "board"), ("aux3", "board"),
                     ("aux4", "board"), ("main", "ref"), ("aux1", "ref")]
    assert [p.total for p in progress] == [len(sequence.shots)] * len(progress)
    assert [p.done for p in progress] == sorted(p.done for p in progress)
    assert progress[-1].done == len(sequence.shots) == 7
    imageset = load_imageset(manifest)
    assert set(imageset.targets) == {"board", "ref"} and "simulated" in imageset.extra
    assert set(imageset.cameras) == {"main", *AUX}
    assert len(imageset.frames) == 4 * 2 + 2 * 2 + 4 * 2 + 4
    for frame in imageset.frames:
        grey = cv2.imread(str(imageset.path_of(frame.image)), cv2.IMREAD_GRAYSCALE)
        asked_for = asked.index((frame.camera, frame.target))
        assert grey is not None and grey[0, 0] == (asked_for + 1) * 10  # its own camera's
    register = imageset.frames_of("register")
    assert {(f.camera, f.target, f.pan_deg, f.tilt_deg) for f in register} == {
        ("main", "ref", 0.0, 0.0), ("aux1", "ref", 0.0, 0.0)}
    readings = [(f.pan_deg, f.tilt_deg) for f in imageset.frames if f.camera == "aux3"]
    assert readings == [(-45.0, 10.0), (45.0, 10.0), (0.0, 0.0), (30.0, 0.0), (0.0, 20.0)]


def test_a_stopped_procedure_resumes_with_the_shots_it_lacks(tmp_path):
    sequence = axes_procedure(TURNTABLE, BOARD, REF, rig_pan_deg=[-45.0, 45.0],
                              rig_tilt_deg=[10.0], pan_sweep_deg=[0.0, 30.0],
                              tilt_sweep_deg=[20.0], register_shots=2, settle_s=0.0)
    turntable, log, asked = FakeTurntable(), [], []
    folder = tmp_path / "set"
    job = acquire_per_target(sequence, folder, turntable, _cameras(turntable, log, asked),
                             place_target=_placer(turntable, log))
    for _ in range(5):  # rig shots, the first register shot and its first report: stopped
        last = next(job)
    job.close()
    assert last.done == 3
    taken = {f.image for f in load_imageset(folder).frames}
    assert len(taken) == 4 * 2 + 2 and len(log) == 11  # and the board placed once
    log.clear()
    progress = []
    run_job(acquire_per_target(sequence, folder, turntable, _cameras(turntable, log, asked),
                               place_target=_placer(turntable, log)), progress.append)
    # the board asked at its second place, then the second register shot and the sweeps
    assert log[0][:3] == ("placed", "ref", 2) and len(log) == 1 + 2 + 4 * 3
    assert progress[0].done == 2 and progress[-1].done == 7  # the rig's done at once
    whole = load_imageset(folder)
    assert len(whole.frames) == 24 and taken <= {f.image for f in whole.frames}


def test_a_board_to_move_and_nobody_to_move_it_is_refused_before_anything_turns(tmp_path):
    sequence = axes_procedure(TURNTABLE, BOARD, REF, rig_pan_deg=[-45.0, 45.0],
                              rig_tilt_deg=[10.0], pan_sweep_deg=[0.0], tilt_sweep_deg=[20.0],
                              register_shots=2, settle_s=0.0)
    turntable, log, asked = FakeTurntable(), [], []
    job = acquire_per_target(sequence, tmp_path / "set", turntable,
                             _cameras(turntable, log, asked))
    with pytest.raises(InputError, match="shot 2 takes the target 'ref' at its place 1, and "
                                         "nobody is there to move it"):
        run_job(job)
    assert turntable.moves == 0 and not log
