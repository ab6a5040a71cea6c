"""Turntable axes from the auxiliary cameras (seed 001): the paper's pipeline and the joint
fit against the twin's truth, on projected corners with known noise."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from core.errors import DegenerateGeometry
from core.geometry.kinematics import Axis, Pose
from core.geometry.targets import Target
from core.procedures.axes import (
    AxesEstimate,
    AxisView,
    _AxesModel,
    carried_into,
    direction_error_deg,
    joint_axes,
    paper_axes,
    position_error_mm,
)
from core.procedures.axes_checks import circle_rms_mm, consistent_corner_order, half_turn_ids
from core.twin.rig import default_rig, sees

RIG = default_rig()
MODELS = {name: camera.model for name, camera in RIG.cameras.items()}
BOARD = RIG.targets["board"].target
AUX = ("aux1", "aux2", "aux3", "aux4")
TO_REFERENCE = RIG.camera_in_world("aux1").inverse()  # world (main at zero) -> aux1
POSES = {c: RIG.camera_in_world(c).then(TO_REFERENCE) for c in AUX}  # T_aux1_cam


def _sweeps(rng, noise_px=0.04, reading_noise_deg=0.003, errors=None):
    """Views of a pan and a tilt sweep; `errors` (if given) collects each shot's true
    angles minus its readings."""
    views = {"pan": [], "tilt": []}
    shot = 0
    for name, readings in (("pan", [(float(a), 0.0) for a in np.arange(-180, 180, 10)]),
                           ("tilt", [(0.0, float(b)) for b in np.arange(-40, 41, 5)])):
        for pan, tilt in readings:
            true = (pan + rng.normal(0, reading_noise_deg), tilt + rng.normal(0, reading_noise_deg))
            if errors is not None:
                errors[shot] = (true[0] - pan, true[1] - tilt)
            board = RIG.board_in_world("board", *true)
            for camera in AUX:
                pose = RIG.board_in_camera(camera, board)
                if not sees(MODELS[camera], BOARD, pose):
                    continue
                uv = MODELS[camera].project(pose.apply(BOARD.object_points()))
                views[name].append(AxisView(camera, f"{shot}-{camera}", shot, pan, tilt,
                                            np.arange(BOARD.point_count),
                                            uv + rng.normal(0, noise_px, uv.shape)))
            shot += 1
    return views


def test_joint_fit_meets_the_figures_and_beats_the_paper():
    views = _sweeps(np.random.default_rng(0))
    truth_pan = RIG.turntable.pan.moved(TO_REFERENCE)
    truth_tilt = RIG.turntable.tilt.moved(TO_REFERENCE)
    paper = paper_axes(views["pan"], views["tilt"], MODELS, POSES, BOARD)
    joint = joint_axes(views["pan"] + views["tilt"], MODELS, POSES, BOARD, paper)
    for found, truth in ((joint.pan, truth_pan), (joint.tilt, truth_tilt)):
        assert direction_error_deg(found, truth) < 0.01  # the project's figures
        assert position_error_mm(found, truth) < 0.05
    for error in (direction_error_deg, position_error_mm):  # each in its own unit
        assert error(joint.pan, truth_pan) < error(paper.pan, truth_pan)
    # the tilt axis beats seed 001's on the seeds' RMS, not on every seed (README): here
    # it is held to its own sigma
    assert direction_error_deg(joint.tilt, truth_tilt) < 3 * joint.tilt_std[0]
    assert position_error_mm(joint.tilt, truth_tilt) < 3 * joint.tilt_std[1]
    assert joint.skew_deg == pytest.approx(0.155, abs=0.02)
    assert joint.miss_mm == pytest.approx(2.08, abs=0.1)
    assert joint.pan_std[0] > 0 and joint.tilt_std[1] > 0
    assert len(joint.reading_errors) == len({v.shot for vs in views.values() for v in vs})


def test_the_joint_fits_jacobian_is_the_derivative_of_its_residuals():
    """The analytic Jacobian against central differences, away from the start (every
    change non-zero) and with the cameras free under a prior: a wrong term would be off
    by a share of its entry, the differences agree to about 1e-10 of the largest."""
    rng = np.random.default_rng(8)
    views = _sweeps(rng)
    every = views["pan"][::3] + views["tilt"][::2]
    paper = paper_axes(views["pan"], views["tilt"], MODELS, POSES, BOARD)
    start = AxesEstimate("start", paper.pan, paper.tilt,
                         board_in_reference=RIG.board_in_world("board", 0.0, 0.0).then(
                             TO_REFERENCE))
    whitener = np.linalg.inv(np.linalg.cholesky(np.diag([1e-5] * 3 + [1e-2] * 3)))
    shots = sorted({v.shot for v in every})
    model = _AxesModel(every, MODELS, POSES, {c: whitener for c in AUX[1:]}, BOARD, start,
                       shots, 0.1, 0.01)
    p = rng.normal(0, 1e-3, model.readings_at + 2 * len(shots))
    analytic = model.jacobian(p).toarray()
    step = 1e-6
    numeric = np.stack([(model.residuals(p + step * e) - model.residuals(p - step * e))
                        / (2 * step) for e in np.eye(p.size)], axis=1)
    assert np.abs(analytic - numeric).max() < 1e-8 * np.abs(numeric).max()


def test_a_sweep_that_covers_too_little_says_how_much():
    views = _sweeps(np.random.default_rng(1))
    short = [v for v in views["tilt"] if abs(v.tilt_deg) <= 5]
    with pytest.raises(DegenerateGeometry, match="the tilt sweep covers 10.0 deg of the circle"):
        paper_axes(views["pan"], short, MODELS, POSES, BOARD)
    with pytest.raises(DegenerateGeometry, match="in 1 frame"):
        paper_axes(views["pan"], short[:1], MODELS, POSES, BOARD)


def test_angle_errors_follow_the_turntables_own():
    """Each shot's reading error measured from the images against the one put in."""
    true_errors = {}
    views = _sweeps(np.random.default_rng(3), reading_noise_deg=0.01, errors=true_errors)
    paper = paper_axes(views["pan"], views["tilt"], MODELS, POSES, BOARD)
    joint = joint_axes(views["pan"] + views["tilt"], MODELS, POSES, BOARD, paper)
    found = np.array([[e.pan_deg, e.tilt_deg] for e in joint.reading_errors.values()])
    real = np.array([true_errors[s] for s in joint.reading_errors])
    # a constant offset cannot be seen (it turns the board's pose with it): compare shapes
    miss = (found - found.mean(axis=0)) - (real - real.mean(axis=0))
    assert np.sqrt(np.mean(miss**2)) < 0.5 * np.sqrt(np.mean(real**2))
    assert joint.reading_noise_deg == pytest.approx(0.01, rel=0.35)
    std = np.array([[e.pan_std_deg, e.tilt_std_deg] for e in joint.reading_errors.values()])
    assert 0.6 < np.sqrt(np.mean((miss / std)**2)) < 1.5  # each point's sigma is honest


def test_a_board_numbered_from_the_other_end_is_renumbered():
    views = _sweeps(np.random.default_rng(4))
    flip = half_turn_ids(BOARD)
    assert np.array_equal(flip, np.arange(BOARD.point_count)[::-1])  # row by row: reversed
    assert half_turn_ids(Target("charuco", (5, 7), 30.0, dictionary="DICT_4X4_50",
                                marker_mm=22.0)) is None
    everything = views["pan"] + views["tilt"]
    turned = {everything[k].image for k in (3, 10, 11, 40, len(everything) - 1)}
    spoilt = [replace(v, ids=flip[v.ids]) if v.image in turned else v for v in everything]
    fixed, renumbered = consistent_corner_order(spoilt, MODELS, POSES, BOARD)
    assert set(renumbered) == turned
    assert all(np.array_equal(a.ids, b.ids) for a, b in zip(fixed, everything, strict=True))
    # most of the views turned over: the first view is then the odd one out
    flipped_all = [replace(v, ids=flip[v.ids]) if v.image not in turned else v
                   for v in everything]
    _, renumbered = consistent_corner_order(flipped_all, MODELS, POSES, BOARD)
    assert set(renumbered) == turned


def test_a_disagreeing_frame_is_left_out():
    views = _sweeps(np.random.default_rng(5))
    everything = views["pan"] + views["tilt"]
    bad = everything[7]
    spoilt = [replace(v, points_px=v.points_px + [0.8, -0.5]) if v is bad else v
              for v in everything]
    paper = paper_axes(spoilt[:len(views["pan"])], spoilt[len(views["pan"]):], MODELS, POSES,
                       BOARD)
    joint = joint_axes(spoilt, MODELS, POSES, BOARD, paper)
    assert list(joint.disagreeing_views) == [bad.image]
    assert len(joint.view_rms) == len(everything) - 1
    truth_pan = RIG.turntable.pan.moved(TO_REFERENCE)
    assert position_error_mm(joint.pan, truth_pan) < 0.05


def test_rig_uncertainty_enters_the_axes():
    """Cameras placed with errors drawn from their covariance: with the covariance given,
    the axes' reported sigma covers their error; without it, it is too small."""
    rng = np.random.default_rng(6)
    covariance = np.diag([np.radians(0.003)**2] * 3 + [0.04**2] * 3)
    placed = {c: (POSES[c].perturbed(rng.multivariate_normal(np.zeros(6), covariance))
                  if c != "aux1" else POSES[c]) for c in AUX}
    views = _sweeps(np.random.default_rng(7))
    paper = paper_axes(views["pan"], views["tilt"], MODELS, placed, BOARD)
    truth = RIG.turntable.pan.moved(TO_REFERENCE)
    blind = joint_axes(views["pan"] + views["tilt"], MODELS, placed, BOARD, paper)
    aware = joint_axes(views["pan"] + views["tilt"], MODELS, placed, BOARD, paper,
                       {c: covariance for c in AUX if c != "aux1"})
    assert position_error_mm(blind.pan, truth) > 3 * blind.pan_std[1]
    for name in ("pan", "tilt"):
        truth = getattr(RIG.turntable, name).moved(TO_REFERENCE)
        found, std = getattr(aware, name), getattr(aware, f"{name}_std")
        assert position_error_mm(found, truth) < 3 * std[1]
        assert direction_error_deg(found, truth) < 3 * std[0]


def test_an_axis_carried_into_another_frame_takes_its_uncertainty():
    """A rotation about z of 1 mrad moves an axis along z at 1000 mm by 1 mm."""
    axis = Axis([0, 0, 1.0], [0, 1000.0, 0])
    covariance = np.zeros((6, 6))
    covariance[2, 2] = 1e-6
    moved, std = carried_into(axis, (0.0, 0.0), Pose.identity(), covariance)
    assert moved.direction == pytest.approx([0, 0, 1])
    assert std[0] == pytest.approx(0.0, abs=1e-6) and std[1] == pytest.approx(1.0, rel=1e-3)
    _, std = carried_into(axis, (0.01, 0.02), Pose.identity(), np.zeros((6, 6)))
    assert std == pytest.approx((0.01, 0.02))


def test_circle_rms_is_the_points_distance_from_their_circles():
    axis = Axis([0, 0, 1.0], [5.0, 0, 0])
    angles = np.radians(np.arange(0, 360, 15))
    frames = [np.array([[5 + r * np.cos(a), r * np.sin(a), h] for r, h in ((50, 0), (80, 10))])
              for a in angles]
    assert circle_rms_mm(frames, axis) == pytest.approx(0.0, abs=1e-9)
    noisy = [f + np.random.default_rng(k).normal(0, 0.01, f.shape) for k, f in enumerate(frames)]
    assert circle_rms_mm(noisy, axis) == pytest.approx(0.01 * np.sqrt(2), rel=0.25)


def test_right_handed_direction_over_a_whole_turn():
    """A sweep all round the circle still gives the axis pointing the readings' way."""
    views = _sweeps(np.random.default_rng(2), reading_noise_deg=0.0)
    paper = paper_axes(views["pan"], views["tilt"], MODELS, POSES, BOARD)
    assert paper.pan.direction @ RIG.turntable.pan.moved(TO_REFERENCE).direction > 0.999


def test_batch_rig_and_axes_on_the_twin(tmp_path, capsys, rendered, shared_detections):
    """The rendered axes scenario through rotvis batch: rig, registration, axes in main."""
    import yaml

    from app.cli.main import main
    from core.calibration.document import load_calibration
    from core.geometry.kinematics import Axis
    from core.twin.rig import load_rig
    from tests.conftest import copied

    folder = rendered("axes", 5)
    truth = yaml.safe_load((folder / "truth.yaml").read_text())
    intrinsics = tmp_path / "intrinsics.yaml"  # the true intrinsics, and nothing else
    intrinsics.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        name: {k: v for k, v in entry.items() if k != "pose_in_reference"}
        for name, entry in truth["cameras"].items()}}))
    out = tmp_path / "calibration.yaml"
    assert main(["batch", str(folder), "-o", str(out), "--calib", str(intrinsics), "-q"]) == 0
    table = yaml.safe_load(out.read_text())["turntable"]
    assert table["frame"] == "main" and table["in_reference"]["frame"] == "aux1"
    for name in ("pan", "tilt"):
        found = Axis(table[name]["direction"], table[name]["point"])
        real = Axis(truth["turntable"][name]["direction"], truth["turntable"][name]["point"])
        # in main, the registration's 0.05 mm dominates (MATH.md section 3)
        assert direction_error_deg(found, real) < 0.02
        assert position_error_mm(found, real) < 4 * table[name]["point_std_mm"]
    assert table["skew_deg"] == pytest.approx(truth["turntable"]["skew_deg"], abs=0.02)
    rig = load_rig(folder / "rig.yaml")  # the board's centre, drawn on its circles
    board = rig.targets["board"]
    centre = rig.camera_in_world("main").inverse().apply(rig.board_in_world("board").apply(
        board.target.object_points().mean(axis=0)[None]))[0]
    assert np.linalg.norm(np.subtract(table["board_centre_at_zero_mm"], centre)) < 0.2
    circles = load_calibration(out).turntable.board_circles()
    pan = Axis(table["pan"]["direction"], table["pan"]["point"])
    radii = [pan.distance_to(p) for p in circles["pan"]]
    assert np.ptp(radii) < 1e-9 and radii[0] == pytest.approx(pan.distance_to(centre), abs=0.2)
    shots = {f["shot"] for f in yaml.safe_load((folder / "imageset.yaml").read_text())["frames"]
             if f["role"].startswith("axis")}
    assert {e["shot"] for e in table["angle_errors"]} == shots  # the curve: every shot
    assert len(table["frame_rms_px"]) == table["frames_used"]
    assert 0 < table["pan"]["rms_mm"] < 0.05 and 0 < table["seed_001"]["tilt"]["rms_mm"] < 0.05
    # "off its circles" is of the axes written: the sweep's board points (PnP with the
    # written intrinsics and rig) about the written axis, not about the axes step's own
    import os

    from core.detection.images import detect_files
    from core.formats.imageset import load_imageset
    from core.geometry.kinematics import Pose
    from core.jobs import run_job
    from core.procedures.axes import AxisView, sweep_rms_mm

    calibration, imageset = load_calibration(out), load_imageset(folder / "imageset.yaml")
    for name in ("pan", "tilt"):
        frames = [f for f in imageset.frames
                  if f.role == f"axis-{name}" and f.image in table["frame_rms_px"]]
        found = run_job(detect_files([(str(imageset.folder / f.image), imageset.targets[f.target],
                                       f.image) for f in frames], workers=1,
                                     cache_folder=os.environ["ROTVIS_CACHE_DIR"]))
        views = [AxisView(f.camera, f.image, f.shot, f.pan_deg, f.tilt_deg, d.ids, d.points_px)
                 for f, d in zip(frames, found, strict=True)]
        models = {f.camera: calibration.cameras[f.camera].model for f in frames}
        poses = {c: calibration.rig.cameras[c].pose if c in calibration.rig.cameras
                 else Pose.identity() for c in models}
        axis = getattr(calibration.turntable.in_reference, name).axis
        assert table["in_reference"][name]["rms_mm"] == pytest.approx(
            sweep_rms_mm(views, models, poses, board.target, axis), rel=1e-3)
    printed = capsys.readouterr().out
    assert "turntable axes (joint adjustment" in printed
    # the turntable's angle error: one figure, the same in the command line and the report
    from core.pipeline.axes import summarize

    [summary] = summarize(load_calibration(out), None)
    rms = summary.figure("turntable.pan_angle_error_rms")
    curve = load_calibration(out).turntable.angle_error_curve("pan")
    pan_shots = {f["shot"] for f in yaml.safe_load((folder / "imageset.yaml").read_text())[
        "frames"] if f["role"] == "axis-pan"}
    assert {e.tilt_deg for e in curve} == {0.0} and pan_shots <= {e.shot for e in curve}
    assert f"{rms.label}: {rms.text}" in printed
    report = tmp_path / "report.html"
    assert main(["report", str(out), "-o", str(report)]) == 0
    assert f"<td>{rms.text}</td>" in report.read_text()
    capsys.readouterr()
    # the same set with a tilt sweep of only -5..+5 deg: one line saying how much it covers
    manifest = yaml.safe_load((folder / "imageset.yaml").read_text())
    manifest["frames"] = [f for f in manifest["frames"]
                          if f["role"] != "axis-tilt" or abs(f["tilt_deg"]) <= 5]
    folder = copied(folder, tmp_path)
    (folder / "short.yaml").write_text(yaml.safe_dump(manifest))
    assert main(["axes", str(folder / "short.yaml"), "-o", str(tmp_path / "short_calib.yaml"),
                 "--calib", str(out), "-q"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.count("\n") == 0 and "the tilt sweep covers 10.0 deg of the circle" in error
    assert not (tmp_path / "short_calib.yaml").exists()
    # one tilt shot's reading 6 deg off what its images show: named and left out
    manifest = yaml.safe_load((folder / "imageset.yaml").read_text())
    wrong = sorted({f["shot"] for f in manifest["frames"] if f["role"] == "axis-tilt"})[4]
    for frame in manifest["frames"]:
        if frame["shot"] == wrong:
            frame["tilt_deg"] += 6.0
    (folder / "wrong.yaml").write_text(yaml.safe_dump(manifest))
    fixed = tmp_path / "wrong_calib.yaml"
    assert main(["axes", str(folder / "wrong.yaml"), "-o", str(fixed), "--calib", str(out),
                 "-q"]) == 0
    said = [line for line in capsys.readouterr().err.splitlines()
            if "from the turn its image shows" in line]
    assert said and all(f"shot {wrong} left out" in line for line in said)
    tilt = yaml.safe_load(fixed.read_text())["turntable"]["tilt"]
    real = Axis(truth["turntable"]["tilt"]["direction"], truth["turntable"]["tilt"]["point"])
    assert direction_error_deg(Axis(tilt["direction"], tilt["point"]), real) < 0.02


def test_circles_fitted_together_are_each_circle_exactly():
    """fit_circles: points on circles of different planes, radii and arcs (a quarter turn
    to a whole one) give back each circle to 1e-9 of its radius; with noise, each set
    fitted with others is the set fitted alone."""
    from core.geometry.circle_fit import fit_circles

    rng = np.random.default_rng(12)
    truths, sets = [], []
    for arc in (np.pi / 2, np.pi, 2 * np.pi):
        normal = rng.normal(size=3)
        normal /= np.linalg.norm(normal)
        e1 = np.cross(normal, rng.normal(size=3))
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(normal, e1)
        centre, radius = rng.normal(size=3) * 300, rng.uniform(50, 400)
        turn = np.linspace(0, arc, 25, endpoint=arc < 2 * np.pi)
        sets.append(centre + radius * (np.cos(turn)[:, None] * e1 + np.sin(turn)[:, None] * e2))
        truths.append((centre, normal, radius))
    for circle, (centre, normal, radius) in zip(fit_circles(np.array(sets)), truths,
                                                 strict=True):
        assert np.linalg.norm(circle.centre - centre) < 1e-9 * radius
        assert abs(circle.radius_mm - radius) < 1e-9 * radius
        assert abs(abs(circle.normal @ normal) - 1) < 1e-12 and circle.rms_mm < 1e-9
    noisy = np.array(sets) + rng.normal(size=np.shape(sets)) * 0.2
    together = fit_circles(noisy)
    for k, circle in enumerate(together):
        alone = fit_circles(noisy[k:k + 1])[0]
        assert np.allclose(circle.centre, alone.centre, rtol=0, atol=1e-9)
        assert abs(circle.radius_mm - alone.radius_mm) < 1e-9
