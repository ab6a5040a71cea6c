"""The digital twin: rig descriptions, scenarios, truth, determinism, bad input."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from app.cli.main import main
from core.calibration.document import load_calibration
from core.detection.images import detect_file
from core.errors import InputError
from core.formats.imageset import load_imageset
from core.geometry.kinematics import Pose
from core.jobs import run_job
from core.twin.rig import default_rig, load_rig, rig_from_document
from core.twin.scenarios import SimulationOptions, simulate
from core.twin.truth import load_truth

SMALL_SWEEP = SimulationOptions(sweep_deg=(-2.0, 2.0, 1.0), workers=1)


def test_rig_description_round_trip(tmp_path):
    rig = default_rig()
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(rig.to_document()))
    again = load_rig(path)
    for camera in rig.cameras:
        for pan, tilt in ((0, 0), (37, -12)):
            a = rig.board_in_camera(camera, rig.board_in_world("board", pan, tilt), pan, tilt)
            b = again.board_in_camera(camera, again.board_in_world("board", pan, tilt), pan,
                                      tilt)
            np.testing.assert_allclose(a.R, b.R, atol=1e-12)
            np.testing.assert_allclose(a.t, b.t, atol=1e-9)


def test_default_rig_has_the_papers_imperfections():
    truth = default_rig().turntable
    assert truth.pan.distance_to(np.zeros(3)) == pytest.approx(82.02, abs=0.01)
    from core.geometry.kinematics import miss_distance_mm, skew_angle_deg
    assert 0.05 < skew_angle_deg(truth.pan, truth.tilt) < 1
    assert 0.5 < miss_distance_mm(truth.pan, truth.tilt) < 5
    assert truth.reading_noise_deg == 0.003


@pytest.mark.parametrize("spoil, words, where", [
    (lambda d: d["turntable"]["pan"].update(direction=[0, -0.9, 0]), "not a unit vector",
     "turntable.pan.direction"),
    (lambda d: d["turntable"]["tilt"].update(direction=[0, 0, 0]), "direction is zero",
     "turntable.tilt.direction"),
    (lambda d: d["cameras"]["aux2"].update(image_size=[0, 1024]), "impossible image size",
     "cameras.aux2"),
    (lambda d: d["cameras"]["main"].update(pose={"R": np.eye(3).tolist(), "t": [0, 0, 0]}),
     "rides the turntable", "cameras.main"),
    (lambda d: d["cameras"]["aux1"].pop("pose"), "needs a pose", "cameras.aux1"),
    (lambda d: d["cameras"]["aux1"].update(pose={"R": [[1, 0, 0], [0, 1, 0], [0, 0, 2]],
                                                 "t": [0, 0, 0]}), "rotation matrix",
     "cameras.aux1.pose"),
    (lambda d: d["targets"]["board"].update(mount="ceiling"), "mount must be",
     "targets.board"),
    (lambda d: d.update(rotvis_rig=3), "newer rotvis", ""),
])
def test_bad_rig_descriptions(tmp_path, spoil, words, where):
    doc = default_rig().to_document()
    spoil(doc)
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(InputError) as err:
        load_rig(path)
    assert words in str(err.value) and where in str(err.value)


def test_look_at_poses_in_a_description():
    doc = default_rig().to_document()
    doc["cameras"]["aux3"]["pose"] = {"position": [0, -250, 1000], "look_at": [0, -250, 0]}
    rig = rig_from_document(doc)
    pose = rig.camera_in_world("aux3")
    np.testing.assert_allclose(pose.R[:, 2], [0, 0, -1], atol=1e-12)  # looks back
    np.testing.assert_allclose(pose.R[:, 1], [0, 1, 0], atol=1e-12)  # upright: y down


def test_a_camera_that_never_sees_the_board(tmp_path, capsys):
    doc = default_rig().to_document()
    doc["cameras"]["aux3"]["pose"] = {"position": [0, -5000, 0], "look_at": [0, -6000, 0],
                                      "up": [0, 0, 1]}
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(doc))
    assert main(["simulate", "axes", "-o", str(tmp_path / "out"), "--rig", str(path)]) == 2
    err = capsys.readouterr().err
    assert "aux3 never see the whole board" in err and len(err.strip().splitlines()) == 1


def test_offset_scenario_truth_and_determinism(tmp_path):
    first = run_job(simulate("offset", tmp_path / "a", seed=5, options=SMALL_SWEEP))
    run_job(simulate("offset", tmp_path / "b", seed=5, options=SMALL_SWEEP))
    run_job(simulate("offset", tmp_path / "c", seed=6, options=SMALL_SWEEP))
    imageset = load_imageset(first)
    assert [f.pan_deg for f in imageset.frames_of("offset")] == [-2.0, -1.0, 0.0, 1.0, 2.0]
    assert [f.pan_deg for f in imageset.frames_of("offset-verify")] == list(range(-6, 7))
    for frame in imageset.frames:
        data = (tmp_path / "a" / frame.image).read_bytes()
        assert data == (tmp_path / "b" / frame.image).read_bytes()
        assert data != (tmp_path / "c" / frame.image).read_bytes()
    truth = load_truth(tmp_path / "a")  # readable as a calibration file
    assert "main" in truth.calibration.cameras
    assert all(s.provenance.simulated for s in truth.calibration.sections())
    offset = truth.calibration.offset.figures
    assert offset.distance_mm == pytest.approx(82.02, abs=0.01)
    assert offset.azimuth_deg == pytest.approx(18.89, abs=0.01)
    np.testing.assert_allclose(np.linalg.norm(offset.move_camera_mm), offset.distance_mm)
    frames = yaml.safe_load((tmp_path / "a" / "truth.yaml").read_text())["frames"][:5]
    assert all(abs(f["true_pan_deg"] - r) < 0.02 for f, r in
               zip(frames, [-2, -1, 0, 1, 2], strict=True))  # reading noise 0.003 deg
    assert truth.distance_after_move_mm < 0.3
    assert yaml.safe_load((tmp_path / "a" / "imageset.yaml").read_text())["simulated"] == {
        "scenario": "offset", "seed": 5}


def test_noise_free_renders_detected_at_the_truth(tmp_path):
    """With the twin's optics (0.6 px blur) and no noise, corners within 0.05 px RMS."""
    options = SimulationOptions(noise_std=0.0, sweep_deg=(-3.0, 3.0, 3.0), workers=1)
    manifest = run_job(simulate("offset", tmp_path, seed=1, options=options))
    imageset = load_imageset(manifest)
    truth = yaml.safe_load((tmp_path / "truth.yaml").read_text())
    model = load_calibration(tmp_path / "truth.yaml").cameras["main"].model
    errors = []
    for frame, frame_truth in list(zip(imageset.frames, truth["frames"], strict=True))[:3]:
        target = imageset.targets[frame.target]
        pose = Pose(**frame_truth["board_in_camera"])
        expected = model.project(pose.apply(target.object_points()))
        found = detect_file(imageset.path_of(frame.image), target)
        assert found.found
        errors.append(min(np.linalg.norm(found.points_px - expected, axis=1),
                          np.linalg.norm(found.points_px - expected[::-1], axis=1),
                          key=np.mean))
    assert np.sqrt(np.mean(np.concatenate(errors) ** 2)) < 0.05


def test_every_frame_holds_the_whole_target(tmp_path):
    manifest = run_job(simulate("localize", tmp_path, seed=2, options=SimulationOptions(
        workers=2)))
    imageset = load_imageset(manifest)
    truth = yaml.safe_load((tmp_path / "truth.yaml").read_text())
    cameras = load_calibration(tmp_path / "truth.yaml").cameras
    assert len({f.position for f in imageset.frames}) == 12
    for frame, frame_truth in zip(imageset.frames, truth["frames"], strict=True):
        model = cameras[frame.camera].model
        target = imageset.targets[frame.target]
        uv = model.project(Pose(**frame_truth["board_in_camera"]).apply(target.object_points()))
        assert uv.min() > 0 and np.all(uv < model.image_size)


def test_main_camera_image_size_option(tmp_path):
    options = SimulationOptions(image_size=(612, 512), sweep_deg=(0.0, 1.0, 1.0), workers=1)
    run_job(simulate("offset", tmp_path, seed=1, options=options))
    model = load_calibration(tmp_path / "truth.yaml").cameras["main"].model
    assert model.image_size == (612, 512)
    assert model.camera_matrix[0, 0] == pytest.approx(1763.25 / 2)


def test_vignetting_and_exposure(tmp_path):
    from core.twin.render import Renderer

    rig = default_rig()
    model = rig.cameras["main"].model
    renderer = Renderer(model, supersample=1)
    wall = rig.targets["wall"].target
    far = Pose(np.eye(3), [0, 0, -100.0])  # behind the camera: the image is all background
    flat = renderer.render(wall, far.R, far.t, background=200)
    dim = renderer.render(wall, far.R, far.t, background=200, vignetting=0.3)
    assert flat.min() == flat.max() == 200
    cx, cy = (int(round(c)) for c in model.camera_matrix[:2, 2])
    assert dim[cy, cx] == 200 and dim[-1, 0] == 140  # the farthest corner: 30 % less light
    bright = renderer.render(wall, far.R, far.t, background=200, exposure=1.5)
    assert bright.min() == 255  # saturated
    with pytest.raises(ValueError):
        renderer.render(wall, far.R, far.t, vignetting=1.2)


def test_vignetted_renders_are_still_detected(tmp_path):
    options = SimulationOptions(vignetting=0.35, exposure=1.1, sweep_deg=(-8.0, 8.0, 8.0),
                                workers=1)
    manifest = run_job(simulate("offset", tmp_path, seed=1, options=options))
    imageset = load_imageset(manifest)
    for frame in imageset.frames:
        assert detect_file(imageset.path_of(frame.image), imageset.targets[frame.target]).found


def test_the_rig_as_it_stands_once_the_main_camera_moved():
    """The twin's world is the main camera at zero readings, wherever its stage put it:
    the moved rig shows every camera and board as the moved camera's renders do."""
    rig = default_rig()
    shift = np.array([-26.5, 0.0, -77.6])  # the stage's move, along the camera's axes
    moved = rig.with_main_camera_moved(shift)
    to_new = Pose(np.eye(3), -shift)
    for pan, tilt in ((0.0, 0.0), (35.0, -12.0)):
        seat = rig.camera_in_world("main", pan, tilt)
        on_stage = Pose(seat.R, seat.t + seat.R @ shift).then(to_new)  # as TwinLiveCamera
        again = moved.camera_in_world("main", pan, tilt)
        np.testing.assert_allclose(again.R, on_stage.R, atol=1e-12)
        np.testing.assert_allclose(again.t, on_stage.t, atol=1e-9)
        for camera in ("main", "aux2"):  # every board seen as before from where it is
            board = rig.board_in_camera(camera, rig.board_in_world("board", pan, tilt), pan,
                                        tilt)
            if camera == "main":
                board = board.then(Pose(np.eye(3), -shift))  # the camera itself moved
            seen = moved.board_in_camera(camera, moved.board_in_world("board", pan, tilt),
                                         pan, tilt)
            np.testing.assert_allclose(seen.t, board.t, atol=1e-9)
    assert moved.turntable.pan.distance_to(np.zeros(3)) == pytest.approx(
        rig.turntable.pan.distance_to(shift), abs=1e-9)


def test_a_new_simulation_replaces_only_a_simulated_set(tmp_path):
    """Over a simulated set: its images replaced, a calibration made from it kept, no
    folder left beside it. Over anything else (a raw set, a photograph): refused."""
    folder = tmp_path / "set"
    run_job(simulate("offset", folder, seed=5, options=SMALL_SWEEP))
    (folder / "calibration.yaml").write_text("mine")
    first = (folder / "truth.yaml").read_bytes()
    run_job(simulate("offset", folder, seed=6, options=SMALL_SWEEP))
    assert (folder / "truth.yaml").read_bytes() != first
    assert (folder / "calibration.yaml").read_text() == "mine"
    assert [p.name for p in tmp_path.iterdir()] == ["set"]
    raw = tmp_path / "raw"
    raw.mkdir()
    (raw / "photo.jpg").write_bytes(b"\xff\xd8")
    with pytest.raises(InputError, match="holds files that are not a simulated image set"):
        run_job(simulate("offset", raw, seed=5, options=SMALL_SWEEP))
    assert [p.name for p in raw.iterdir()] == ["photo.jpg"]
