"""Optical centre to pan axis (seed 000): the closed form against the paper's tables, the
joint fit and the coordinate-transformation method against the twin's truth, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from app.cli.main import main
from benchmarks.seed000_tables import TABLE_2, TABLE_3, rounding_allowance, row_distance
from core.geometry.camera import CameraModel
from core.geometry.kinematics import Axis
from core.geometry.targets import Target
from core.procedures.offset import (
    OffsetView,
    coordinate_transformation,
    cramer_rao_distance_std,
    joint_fit,
)
from core.procedures.offset_closed_form import closed_form_on_frames
from core.twin.rig import board_facing


@pytest.mark.parametrize("row", TABLE_2)
def test_seed_000_table_2(row):
    assert row_distance(row) == pytest.approx(50.0, abs=0.015)  # printed pixels: ±0.005 px


@pytest.mark.parametrize("row", TABLE_3)
def test_seed_000_table_3_to_the_printed_digits(row):
    """Each printed l lies within what the rounding of the printed pixels (±0.005 px)
    and of l itself (±0.005 mm) allows."""
    assert abs(row_distance(row) - row[-1]) <= rounding_allowance(row)


def test_offset_pairs_command(tmp_path, capsys):
    csv = tmp_path / "pairs.csv"
    csv.write_text("u1_before,v1_before,u2_before,v2_before,u1_after,v1_after,u2_after,v2_after,"
                   "distance_mm\n1000,810,730,810,805.79,804.28,541.27,809.32,135\n"
                   "1030,720,790,720,834.65,715.55,600.80,718.71,120\n")
    assert main(["offset-pairs", str(csv), "--fx", "1700", "--fy", "1700", "--cx", "600",
                 "--cy", "500", "--angle", "6", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["per_pair_mm"] == pytest.approx([50.0, 50.0], abs=0.015)
    csv.write_text("u1_before,v1_before\n1,2\n")
    assert main(["offset-pairs", str(csv), "--fx", "1700", "--fy", "1700", "--cx", "600",
                 "--cy", "500", "--angle", "6"]) == 2
    assert "the header lacks" in capsys.readouterr().err


CAMERA = CameraModel(np.array([[1700.0, 0, 600], [0, 1700.0, 500], [0, 0, 1]]), np.zeros(5),
                     (1224, 1025))
BOARD = Target("chessboard", (11, 8), 15.0)


def _views(axis, readings, rng, noise_px=0.29):
    board0 = board_facing(BOARD, [0, 0, 850], [0, 0, 0])
    ids = np.arange(BOARD.point_count)
    views = []
    for reading in readings:
        pose = board0.then(axis.motion(reading).inverse())
        uv = CAMERA.project(pose.apply(BOARD.object_points()))
        views.append(OffsetView(f"{reading}", float(reading), ids,
                                uv + rng.normal(0, noise_px, uv.shape)))
    return views, board0


def test_closed_form_holds_only_in_its_geometry():
    rng = np.random.default_rng(0)
    along = Axis([0, 1.0, 0], [0, 0, -50.0])  # seed 000's model: behind, parallel to y
    views, _ = _views(along, [0.0, 12.0], rng, noise_px=0.0)
    good = closed_form_on_frames(CAMERA, BOARD.object_points(), views[0].ids,
                                 views[0].points_px, views[1].ids, views[1].points_px, 12.0)
    assert good.mean_mm == pytest.approx(50.0, abs=1e-6) and good.assumption_holds
    aside = Axis([0, 1.0, 0], [20.0, 0, -50.0])  # a sideways component
    views, _ = _views(aside, [0.0, 12.0], rng, noise_px=0.0)
    bad = closed_form_on_frames(CAMERA, BOARD.object_points(), views[0].ids,
                                views[0].points_px, views[1].ids, views[1].points_px, 12.0,
                                noise_px=0.0)
    assert not bad.assumption_holds and abs(bad.mean_mm - np.hypot(20, 50)) > 1.0


def test_joint_fit_reaches_the_bound_and_is_honest():
    """Seed 000's geometry, -12..12 deg in 1.5 deg steps: the bound is about 0.029 mm.
    Over 40 seeded runs the errors' spread is the bound's (the RMS of 40 errors is
    good to about 11 %: 0.8 to 1.25 is two of that) and the reported sigma's too."""
    axis = Axis([0, -1.0, 0], [0, 0, -50.0])
    readings = np.arange(-12, 12.01, 1.5)
    board0 = board_facing(BOARD, [0, 0, 850], [0, 0, 0])
    bound = cramer_rao_distance_std(CAMERA, BOARD, axis, board0, readings, 0.29)
    assert bound == pytest.approx(0.029, abs=0.002)
    rng = np.random.default_rng(4)
    errors, reported = [], []
    for _ in range(40):
        views, _ = _views(axis, readings, rng)
        fit = joint_fit(CAMERA, BOARD, views, reading_noise_deg=0.0)
        errors.append(fit.distance_mm - 50.0)
        reported.append(fit.distance_std_mm)
    spread = np.sqrt(np.mean(np.square(errors)))
    assert 0.8 < spread / bound < 1.25  # reaches the bound
    assert 0.8 < spread / np.mean(reported) < 1.25  # honest


def test_methods_in_any_direction():
    rng = np.random.default_rng(6)
    direction = np.array([np.sin(2.0), 0, np.cos(2.0)])  # beside and in front of the camera
    axis = Axis([0, -1.0, 0], -60.0 * direction)
    views, _ = _views(axis, np.arange(-12, 12.01, 1.0), rng)
    joint = joint_fit(CAMERA, BOARD, views)
    assert joint.distance_mm == pytest.approx(60.0, abs=4 * joint.distance_std_mm + 0.01)
    assert joint.azimuth_deg == pytest.approx(np.degrees(2.0), abs=1.0)  # c = -move = 60 dir
    transform = coordinate_transformation(CAMERA, BOARD, views)
    assert transform.distance_mm == pytest.approx(60.0, abs=8.0)


@pytest.fixture
def offset_set(rendered, shared_detections):
    return rendered("offset", 3, sweep_deg=(-9.0, 9.0, 1.5))


def _run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_offset_on_the_twin(offset_set, tmp_path, capsys):
    out = tmp_path / "calibration.yaml"
    code, stdout, err = _run(["offset", str(offset_set), "-o", str(out), "--calib",
                              str(offset_set / "truth.yaml"), "--json", "-q"], capsys)
    assert code == 0
    offset = yaml.safe_load(out.read_text())["offset"]
    truth = yaml.safe_load((offset_set / "truth.yaml").read_text())["offset"]
    assert offset["method"] == "adjustment"
    assert abs(offset["distance_mm"] - truth["distance_mm"]) < 4 * offset["distance_std_mm"]
    assert abs(offset["azimuth_deg"] - truth["azimuth_deg"]) < 4 * offset["azimuth_std_deg"]
    np.testing.assert_allclose(offset["move_camera_mm"], truth["move_camera_mm"], atol=0.5)
    assert offset["move_world_mm"]["dZ"] == pytest.approx(truth["move_world_mm"]["dZ"],
                                                           abs=0.5)
    assert 0.001 < offset["reading_noise_deg"] < 0.006  # the twin's 0.003 deg, estimated
    assert len(offset["per_pair_mm"]) == 10
    assert set(offset["methods"]) == {"adjustment", "joint", "coordinate_transformation",
                                      "closed_form"}
    assert "closed form's assumption" in err  # azimuth 19 deg: the offset is not along z
    check = offset["verification"]
    assert check["frames"] == 13 and len(check["xyz_std_mm"]) == 3
    assert check["distance_mm"] < 1.0
    assert json.loads(stdout)["offset"]["distance_mm"] == offset["distance_mm"]


def _spoiled(offset_set, tmp_path, change):
    import shutil

    folder = tmp_path / "set"
    shutil.copytree(offset_set, folder)
    doc = yaml.safe_load((folder / "imageset.yaml").read_text())
    change(doc, folder)
    (folder / "imageset.yaml").write_text(yaml.safe_dump(doc))
    return folder


def _sweep(doc):
    return [f for f in doc["frames"] if f["role"] == "offset"]


@pytest.mark.parametrize("change, words", [
    (lambda d, f: [x.update(pan_deg=0.0) for x in _sweep(d)], "the readings are all one angle"),
    (lambda d, f: _sweep(d)[2].pop("pan_deg"), "needs the turntable's reading"),
    (lambda d, f: d.update(frames=_sweep(d)[:1]), "covers 0.0 deg of the circle in 1 frame(s)"),
])
def test_bad_sweeps_exit_2(offset_set, tmp_path, capsys, change, words):
    folder = _spoiled(offset_set, tmp_path, change)
    out = tmp_path / "c.yaml"
    code, _, err = _run(["offset", str(folder), "-o", str(out), "--calib",
                         str(folder / "truth.yaml"), "-q"], capsys)
    assert code == 2 and words in err and not out.exists()


def test_intrinsics_of_another_resolution_are_refused(offset_set, tmp_path, capsys):
    """Another camera's intrinsics (640 x 480, f = 600) on the set's 1224 x 1025 images:
    one line, exit 2, nothing written (it gave 1208 mm for a true 82 mm)."""
    doc = yaml.safe_load((offset_set / "truth.yaml").read_text())
    doc["cameras"]["main"].update(image_size=[640, 480],
                                  camera_matrix=[[600.0, 0, 319.5], [0, 600.0, 239.5], [0, 0, 1]])
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(doc))
    out = tmp_path / "c.yaml"
    code, _, err = _run(["offset", str(offset_set), "-o", str(out), "--calib", str(other),
                         "-q"], capsys)
    assert code == 2 and not out.exists()
    assert "camera main: its intrinsics are for 640 × 480 px images, its images here are" in err


@pytest.mark.parametrize("reading", [-500.0, 1.0e308, 4.5])
def test_a_reading_the_images_contradict_is_left_out_and_named(offset_set, tmp_path, capsys,
                                                               reading):
    """One frame's pan_deg wrong (a typo, or absurd): named and left out before any fit,
    and the result is the one without it (with it: 871 mm for a true 82 mm, or no answer
    at all for 1e308)."""
    def spoil(doc, folder):
        _sweep(doc)[5]["pan_deg"] = reading

    folder = _spoiled(offset_set, tmp_path, spoil)
    out = tmp_path / "c.yaml"
    code, _, err = _run(["offset", str(folder), "-o", str(out), "--calib",
                         str(folder / "truth.yaml"), "-q"], capsys)
    assert code == 0
    bad = [line for line in err.splitlines() if "from the turn its image shows" in line]
    assert len(bad) == 1 and f"pan_deg {reading:g} is" in bad[0] and "left out" in bad[0]
    offset = yaml.safe_load(out.read_text())["offset"]
    truth = yaml.safe_load((folder / "truth.yaml").read_text())["offset"]
    assert abs(offset["distance_mm"] - truth["distance_mm"]) < 4 * offset["distance_std_mm"]


@pytest.mark.parametrize("change, words", [
    (lambda c: c.update(camera_matrix=[[1, 2], [3, 4]]), "'camera_matrix' must be a 3x3 matrix"),
    (lambda c: c.update(dist_coeffs=[0.1, 0.2, 0.0]), "dist_coeffs must have 4, 5, 8, 12 or 14"),
    (lambda c: c["camera_matrix"][0].__setitem__(0, 0.0), "with positive focal lengths"),
    (lambda c: c["camera_matrix"][1].__setitem__(1, float("nan")), "positive focal lengths"),
])
def test_a_broken_camera_entry_says_what_is_wrong(offset_set, tmp_path, capsys, change, words):
    doc = yaml.safe_load((offset_set / "truth.yaml").read_text())
    change(doc["cameras"]["main"])
    broken = tmp_path / "broken.yaml"
    broken.write_text(yaml.safe_dump(doc))
    code, _, err = _run(["offset", str(offset_set), "-o", str(tmp_path / "c.yaml"), "--calib",
                         str(broken), "-q"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "broken.yaml.cameras.main: " in err and words in err


def test_no_intrinsics(offset_set, tmp_path, capsys):
    code, _, err = _run(["offset", str(offset_set), "-o", str(tmp_path / "c.yaml"), "-q"],
                        capsys)
    assert code == 2 and "no intrinsics for camera main" in err


def test_lost_board_and_two_frames(offset_set, tmp_path, capsys):
    def lose_one(doc, folder):
        (folder / _sweep(doc)[3]["image"]).write_bytes(b"")

    folder = _spoiled(offset_set, tmp_path, lose_one)
    out = tmp_path / "c.yaml"
    code, _, err = _run(["offset", str(folder), "-o", str(out), "--calib",
                         str(folder / "truth.yaml"), "-q"], capsys)
    assert code == 0 and "frame left out" in err
    disagreeing = err.count("in the joint adjustment is over 3 times that of its kind")
    offset = yaml.safe_load(out.read_text())["offset"]
    assert offset["frames_used"] + sum(1 for line in err.splitlines() if "offset_main" in line
                                       and "joint adjustment" in line) == 12
    assert disagreeing <= 2  # the twin's frame 4 disagrees with the rest, and is named

    two = _spoiled(offset_set, tmp_path / "two",
                   lambda d, f: d.update(frames=[_sweep(d)[0], _sweep(d)[-1]]))
    code, _, err = _run(["offset", str(two), "-o", str(tmp_path / "two.yaml"), "--calib",
                         str(two / "truth.yaml"), "-q"], capsys)
    assert code == 0 and "two frames only" in err


def test_plan_offset(capsys):
    assert main(["plan", "offset", "--accuracy-mm", "0.03", "--reading-noise-deg", "0",
                 "--json"]) == 0
    exact = json.loads(capsys.readouterr().out)["plan"]
    assert exact["distance_std_mm"] <= 0.03
    assert main(["plan", "offset", "--accuracy-mm", "0.0001"]) == 0
    assert "no sweep reaches" in capsys.readouterr().out


def test_the_turntables_reading_noise_enters_the_plan():
    """0.003 deg a reading (the twin's turntable) widens a short sweep's bound several
    times: planned without it, the wizard promised 0.044 mm and measured 0.6 mm."""
    from core.planning.offset_sweep import face_on, plan_offset_sweep
    from core.twin.rig import default_rig

    rig = default_rig()
    camera, board = rig.cameras["main"].model, rig.targets["wall"].target
    from core.procedures.noise import SHOTS_TO_ESTIMATE_READING_NOISE

    exact = plan_offset_sweep(camera, board, face_on(board, 850.0), 0.29, 0.05, 82.0)
    noisy = plan_offset_sweep(camera, board, face_on(board, 850.0), 0.29, 0.05, 82.0, 0.003)
    short = {(o.range_deg, o.step_deg): o.distance_std_mm for o in exact.options}
    for option in noisy.options:  # a sweep too short to estimate the noise: the fit's
        if option.frames >= SHOTS_TO_ESTIMATE_READING_NOISE:  # own weight, either way
            assert option.distance_std_mm > short[(option.range_deg, option.step_deg)]
        else:
            assert option.distance_std_mm == short[(option.range_deg, option.step_deg)]
    assert noisy.options[0].distance_std_mm > 3 * short[(noisy.options[0].range_deg,
                                                          noisy.options[0].step_deg)]
    assert noisy.chosen is None or noisy.chosen.frames > exact.chosen.frames


def test_the_plans_sigma_is_what_the_planned_sweep_gives():
    """The plan's bound is the sweep's: on the twin (its turntable finer than the fit's
    first guess of the readings' noise), the planned sweep's fits over seeds spread as
    the plan said, print the sigma it said, and hold the true distance within 3 of it.
    Planned at the turntable's own noise, a sweep of five frames was promised 0.099 mm;
    too short for the fit to estimate the readings' noise, it printed 0.46 mm."""
    from core.planning.offset_sweep import plan_offset_sweep
    from core.twin.projected import projected_set
    from core.twin.rig import default_rig
    from core.twin.scenarios import SimulationOptions

    rig, noise_px, reading_noise_deg = default_rig(), 0.02, 0.001
    camera, wall = rig.cameras["main"].model, rig.targets["wall"]
    board = rig.board_in_camera("main", wall.pose_in_world)  # as an image at pan 0 shows it
    plan = plan_offset_sweep(camera, wall.target, board, noise_px, 0.1, 82.0, reading_noise_deg)
    chosen = plan.chosen
    sweep = (-chosen.range_deg, chosen.range_deg, chosen.step_deg)
    true_mm = rig.turntable.pan.distance_to(np.zeros(3))
    errors, printed = [], []
    for seed in range(12):
        made = projected_set("offset", seed, noise_px, SimulationOptions(
            sweep_deg=sweep, reading_noise_deg=reading_noise_deg))
        views = [OffsetView(f.image, f.pan_deg, d.ids, d.points_px)
                 for f, d in made.frames if f.role == "offset"]
        assert len(views) == chosen.frames
        fit = joint_fit(camera, wall.target, views,
                        start=coordinate_transformation(camera, wall.target, views))
        errors.append(fit.distance_mm - true_mm)
        printed.append(fit.distance_std_mm)
    errors, printed = np.array(errors), np.array(printed)
    spread = float(np.sqrt(np.mean(errors**2)))
    print(f"planned ±{chosen.range_deg:g} in {chosen.step_deg:g}: {chosen.frames} frames, "
          f"{chosen.distance_std_mm:.4f} mm; spread {spread:.4f}, printed "
          f"{printed.mean():.4f} mm")
    assert 0.5 < spread / chosen.distance_std_mm < 2.0
    assert 0.5 < printed.mean() / chosen.distance_std_mm < 2.0
    assert np.all(np.abs(errors) < 3 * printed)


def test_a_sweep_too_small_says_what_a_wider_one_gives(offset_set, tmp_path, capsys):
    folder = _spoiled(offset_set, tmp_path, lambda d, f: d.update(
        frames=[x for x in _sweep(d) if abs(x["pan_deg"]) <= 1.5]))
    code, _, err = _run(["offset", str(folder), "-o", str(tmp_path / "c.yaml"), "--calib",
                         str(folder / "truth.yaml"), "-q"], capsys)
    assert code == 0
    assert "the sweep covers only -1.5 to 1.5 deg" in err and "would give" in err



def test_the_planner_proposes_only_sweeps_that_keep_the_board_in_view():
    """A sweep that turns the board out of view takes frames that are lost: every
    candidate keeps the whole board in every frame, and one seen off-centre (PnP from an
    image) narrows the sweeps."""
    import numpy as np

    from core.planning.offset_sweep import face_on, plan_offset_sweep
    from core.twin.rig import board_facing, default_rig

    rig = default_rig()
    camera, board = rig.cameras["main"].model, rig.targets["wall"].target
    ahead = plan_offset_sweep(camera, board, face_on(board, 850.0), 0.29, 0.05, 82.0, 0.003)
    for option in ahead.options:
        readings = np.arange(-option.range_deg, option.range_deg + option.step_deg / 2,
                             option.step_deg)
        assert option.frames == len(readings)
    aside = board_facing(board, [-120.0, -60.0, 850.0], [0.0, 0.0, 0.0])
    off_centre = plan_offset_sweep(camera, board, aside, 0.29, 0.05, 82.0, 0.003)
    assert max(o.range_deg for o in off_centre.options) < max(o.range_deg
                                                              for o in ahead.options)
