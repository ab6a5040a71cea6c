"""Acquisition sequences: the sequence file, the runner on the simulated rig, an
interrupted run resumed, a camera that fails, and `rotvis acquire` turning the
emulated PI controller over a real pseudo-terminal while the twin's cameras render."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml

from core.acquisition.sequences import acquire, load_sequence
from core.errors import DeviceError, InputError
from core.formats.imageset import load_imageset
from core.jobs import run_job
from core.twin.rig import default_rig
from devices.cameras.replay import ReplayCamera
from devices.cameras.twin import TwinLiveCamera
from devices.controllers.sim import sim_turntable
from tests.conftest import interruptible_by_ctrl_c

SEQUENCE = {
    "rotvis_sequence": 1,
    "turntable": {"driver": "sim", "axes": {"pan": "pan", "tilt": "tilt"}},
    "settle_s": 0.0,
    "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
    "cameras": {"main": {"backend": "twin", "target": "wall"}},
    "shots": [{"role": "offset", "target": "wall", "cameras": ["main"],
               "pan_deg": {"from": -4, "to": 4, "step": 2}}],
}


def _sequence(tmp_path, **changes):
    path = tmp_path / "sequence.yaml"
    path.write_text(yaml.safe_dump({**SEQUENCE, **changes}))
    return path


def test_the_sequence_file(tmp_path):
    sequence = load_sequence(_sequence(tmp_path))
    assert [s.pan_deg for s in sequence.shots] == [-4.0, -2.0, 0.0, 2.0, 4.0]
    assert sequence.shots[3].image("main") == "img/offset_main_0003.png"
    for shots, message in (([{"role": "dance", "target": "wall"}], "role 'dance'"),
                           ([{"role": "offset", "target": "moon"}], "target 'moon'"),
                           ([{"role": "offset", "target": "wall", "cameras": ["aux9"]}],
                            "aux9 not among the cameras"),
                           ([{"role": "offset", "target": "wall",
                              "pan_deg": {"from": 5, "to": 1, "step": 1}}], "from <= to")):
        with pytest.raises(InputError, match=message):
            load_sequence(_sequence(tmp_path, shots=shots))


def test_an_interrupted_acquisition_resumes(tmp_path):
    sequence = load_sequence(_sequence(tmp_path))
    turntable = sim_turntable()
    cameras = {"main": TwinLiveCamera("main", "wall", turntable, {"pan": "pan",
                                                                 "tilt": "tilt"})}
    folder = tmp_path / "set"
    job = acquire(sequence, folder, turntable, cameras, simulated=True)
    for _ in range(3):  # the first report, then two shots: then the operator stops it
        next(job)
    job.close()
    partial = load_imageset(folder)
    assert [f.image for f in partial.frames] == ["img/offset_main_0000.png",
                                                 "img/offset_main_0001.png"]
    assert partial.frames[1].pan_deg == pytest.approx(-2.0)  # read back from the turntable
    run_job(acquire(sequence, folder, turntable, cameras, simulated=True))
    whole = load_imageset(folder)
    assert len(whole.frames) == 5 and len({f.image for f in whole.frames}) == 5
    assert whole.extra["simulated"]
    assert all((folder / f.image).stat().st_size > 1000 for f in whole.frames)


def test_a_rerun_with_another_sequence_says_so_and_keeps_the_set(tmp_path):
    """A finished set, then the sweep edited (every 1 deg instead of 2): the rerun had
    taken nothing and kept the old sweep without a word."""
    turntable = sim_turntable()
    cameras = {"main": TwinLiveCamera("main", "wall", turntable, {"pan": "pan",
                                                                 "tilt": "tilt"})}
    folder = tmp_path / "set"
    run_job(acquire(load_sequence(_sequence(tmp_path)), folder, turntable, cameras))
    before = (folder / "imageset.yaml").read_bytes()
    edited = load_sequence(_sequence(tmp_path, shots=[
        {"role": "offset", "target": "wall", "cameras": ["main"],
         "pan_deg": {"from": -4, "to": 4, "step": 1}}]))
    with pytest.raises(InputError, match=r"the sequence changed since this set was taken "
                       r"\(img/offset_main_0001.png: pan -2 deg there, -3 now and 3 more\): "
                       "acquire into a new folder"):
        run_job(acquire(edited, folder, turntable, cameras))
    assert (folder / "imageset.yaml").read_bytes() == before
    run_job(acquire(load_sequence(_sequence(tmp_path)), folder, turntable, cameras))


def test_a_camera_that_fails_keeps_the_frames_taken(tmp_path):
    sequence = load_sequence(_sequence(tmp_path))
    turntable = sim_turntable()
    source = tmp_path / "source"
    run_job(acquire(load_sequence(_sequence(tmp_path, shots=[
        {"role": "offset", "target": "wall", "pan_deg": {"from": 0, "to": 2, "step": 1}}])),
        source, turntable, {"main": TwinLiveCamera("main", "wall", turntable,
                                                   {"pan": "pan"})}))
    replay = {"main": ReplayCamera(str(source), "main")}  # three images for five shots
    with pytest.raises(DeviceError, match="no more images"):
        run_job(acquire(sequence, tmp_path / "set", turntable, replay))
    assert len(load_imageset(tmp_path / "set").frames) == 3


def test_rotvis_acquire_turns_the_emulated_controller(tmp_path, capsys):
    from app.cli.main import main

    emulator = subprocess.Popen([sys.executable, "-m", "app", "device", "emulate", "pi-gcs"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        port = emulator.stdout.readline().strip()
        assert main(["device", "home", "--driver", "pi-gcs", "--port", port]) == 0
        sequence = _sequence(tmp_path, turntable={"driver": "pi-gcs", "port": port,
                                                  "axes": {"pan": "1", "tilt": "2"}})
        out = tmp_path / "sweep"
        assert main(["acquire", str(sequence), "-o", str(out), "-q"]) == 0
        frames = load_imageset(out).frames
        assert [f.pan_deg for f in frames] == pytest.approx([-4, -2, 0, 2, 4])
        # and the sweep is a real offset set: rotvis finds seed 000's 82.02 mm in it
        truth = tmp_path / "truth.yaml"
        model = default_rig().cameras["main"].model
        truth.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {"main": {
            "image_size": list(model.image_size),
            "camera_matrix": model.camera_matrix.tolist(),
            "dist_coeffs": model.dist_coeffs.tolist()}}}))
        calibration = tmp_path / "calibration.yaml"
        assert main(["offset", str(out), "--calib", str(truth), "-o", str(calibration),
                     "-q"]) == 0
        offset = yaml.safe_load(calibration.read_text())["offset"]
        assert offset["distance_mm"] == pytest.approx(82.02, abs=4 * offset["distance_std_mm"])
    finally:
        emulator.terminate()
        emulator.wait(timeout=5)


def test_rotvis_acquire_interrupted_then_resumed(tmp_path):
    """Ctrl-C in the middle of `rotvis acquire`: a valid, partial set; the same command
    again finishes it."""
    import signal
    import time

    # Settling 1 s a shot leaves 4 s between the first shot's manifest and the end: a
    # test worker starved by a busy machine once sent its Ctrl-C after 0.4 s shots had
    # all been taken.
    sequence = _sequence(tmp_path, settle_s=1.0)
    out = tmp_path / "sweep"
    command = [sys.executable, "-m", "app", "acquire", str(sequence), "-o", str(out), "-q"]
    running = subprocess.Popen(command, stderr=subprocess.PIPE, text=True,
                               preexec_fn=interruptible_by_ctrl_c)
    deadline = time.monotonic() + 60
    while not (out / "imageset.yaml").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    running.send_signal(signal.SIGINT)
    _, err = running.communicate(timeout=30)
    assert running.returncode == 1 and "keeps every shot taken" in err
    taken = len(load_imageset(out).frames)
    assert 1 <= taken < 5
    finished = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert finished.returncode == 0, finished.stderr
    assert [f.pan_deg for f in load_imageset(out).frames] == pytest.approx([-4, -2, 0, 2, 4])


REGISTER = {"targets": {"ref": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 25}},
            "shots": [{"role": "register", "target": "ref", "cameras": ["main", "aux1"],
                       "place": place} for place in (1, 2)]}


def test_the_twin_moves_its_board_to_each_place_of_a_sequence(tmp_path):
    """A sequence whose register shots take the reference board at places 1 and 2, taken
    by the twin's cameras with `rotvis acquire`: the twin moves its board itself, so
    each shot shows it elsewhere, where the rig description's register places put it."""
    import numpy as np

    from app.cli.main import main
    from core.detection.images import read_image
    from core.detection.points import detect_target

    sequence = load_sequence(_sequence(tmp_path, cameras={
        "main": {"backend": "twin"}, "aux1": {"backend": "twin"}}, **REGISTER))
    assert [s.place for s in sequence.shots] == [1, 2]
    out = tmp_path / "register"
    assert main(["acquire", str(tmp_path / "sequence.yaml"), "-o", str(out), "-q"]) == 0
    imageset = load_imageset(out)
    rig, target = default_rig(), sequence.targets["ref"]
    for frame in imageset.frames:
        found = detect_target(read_image(imageset.path_of(frame.image)), target)
        pose = rig.board_in_camera(frame.camera, rig.register_place("ref", frame.shot + 1))
        model = rig.cameras[frame.camera].model
        expected = model.project(pose.apply(target.object_points()[found.ids]))
        assert np.abs(found.points_px - expected).max() < 1.0  # there, not elsewhere


def test_rotvis_acquire_asks_the_operator_to_move_the_board(tmp_path):
    """Cameras that are not the twin's: `rotvis acquire` asks on the terminal for each
    place of the board before its shot and waits for Enter; with nobody to answer, one
    line and the shots taken kept."""
    source = tmp_path / "source"
    run_job(acquire(load_sequence(_sequence(tmp_path)), source, sim_turntable(), {
        "main": TwinLiveCamera("main", "wall", sim_turntable(), {"pan": "pan"})}))
    replay = {"backend": "replay", "imageset": str(source), "camera": "main"}
    sequence = _sequence(tmp_path, cameras={"main": replay, "aux1": replay}, **REGISTER)
    command = [sys.executable, "-m", "app", "acquire", str(sequence), "-q"]
    answered = subprocess.run([*command, "-o", str(tmp_path / "a")], input="\n\n",
                              capture_output=True, text=True, timeout=120)
    assert answered.returncode == 0, answered.stderr
    asked = [line for line in answered.stderr.splitlines() if line.startswith("Move")]
    assert asked == [f"Move the board 'ref' to its place {k} of 2: wholly in view of main, "
                     "aux1, at another distance and tilt than before, and leave it still; "
                     "then press Enter." for k in (1, 2)]
    assert len(load_imageset(tmp_path / "a").frames) == 4
    silent = subprocess.run([*command, "-o", str(tmp_path / "b")], input="\n",
                            capture_output=True, text=True, timeout=120)
    assert silent.returncode == 2
    assert silent.stderr.strip().splitlines()[-1].endswith(
        "no answer to the move of the board 'ref' to its place 2 (standard input closed): "
        "run rotvis acquire at a terminal")
    assert len(load_imageset(tmp_path / "b").frames) == 2  # the first shot kept
