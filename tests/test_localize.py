"""Omnidirectional localization: positions through the turntable's axes against the twin's
truth, on projected points with known noise, and end to end on rendered images."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from core.calibration.covariance import NamedCovariance
from core.calibration.localization import LocalizationSection, LocatedPosition
from core.calibration.provenance import Provenance
from core.errors import InputError
from core.formats.positions import (
    ReferenceDistance,
    read_reference_distances,
    reference_comparison,
)
from core.geometry.circle_bias import ellipse_centre_bias_px
from core.geometry.targets import Target
from core.procedures.localize import CalibratedTurntable, LocalizeView, locate
from core.twin.rig import board_facing, default_rig, sees

RIG = default_rig()
CAMERA = RIG.cameras["main"].model
DOTS = Target("circles", (7, 7), 15.0, diameter_mm=7.5)
TABLE = CalibratedTurntable(RIG.turntable.pan, RIG.turntable.tilt, reading_noise_deg=0.003)


def _views(centre, readings, rng, noise_px=0.03, reading_noise_deg=0.003,
           turntable=RIG.turntable, target=DOTS):
    """Frames of the dots centred at `centre` (main frame, mm) facing the rig, seen at
    each of `readings` (pan, tilt) with the true angles off by the reading noise."""
    board = board_facing(target, centre, turntable.pan.foot(np.zeros(3)))
    views = []
    for k, (pan, tilt) in enumerate(readings):
        true = (pan + rng.normal(0, reading_noise_deg), tilt + rng.normal(0, reading_noise_deg))
        in_camera = board.then(turntable.motion(*true).inverse())
        assert sees(CAMERA, target, in_camera)
        uv = CAMERA.project(in_camera.apply(target.object_points()))
        views.append(LocalizeView(f"{k}.png", "P", pan, tilt, np.arange(target.point_count),
                                  uv + rng.normal(0, noise_px, uv.shape)))
    return views, board.apply(target.object_points().mean(axis=0))


def _aimed(centre):
    """Readings that turn the camera roughly towards `centre`."""
    return (float(np.degrees(np.arctan2(-centre[0], centre[2]))),
            float(np.degrees(np.arctan2(-centre[1], np.hypot(centre[0], centre[2])))))


@pytest.mark.parametrize("centre", [(300, -100, 900), (-1100, 200, -500), (0, -600, -1300)])
def test_positions_all_around_within_their_sigma(centre):
    rng = np.random.default_rng(abs(int(sum(centre))))
    pan, tilt = _aimed(np.array(centre, float))
    views, truth = _views(np.array(centre, float), [(pan, tilt), (pan + 1, tilt - 0.7)], rng)
    found = locate("P", views, CAMERA, DOTS, TABLE)
    error = np.linalg.norm(found.xyz_mm - truth)
    assert error < 0.3  # the project's largest error
    assert error < 3 * found.radial_std_mm
    assert found.frames == 2 and found.rms_px < 0.1


@pytest.mark.parametrize("target", [Target("acircles", (4, 11), 20.0, diameter_mm=8.0),
                                    Target("chessboard", (11, 8), 15.0)])
def test_other_targets(target):
    centre = np.array([-200.0, 100.0, 1000.0])
    pan, tilt = _aimed(centre)
    views, truth = _views(centre, [(pan, tilt), (pan - 1, tilt + 1)], np.random.default_rng(5),
                          target=target)
    found = locate("P", views, CAMERA, target, TABLE)
    assert np.linalg.norm(found.xyz_mm - truth) < 3 * found.radial_std_mm
    assert (found.circle_bias_px > 0) == (target.kind == "acircles")


def test_frames_fuse_into_a_smaller_uncertainty():
    centre = np.array([400.0, -50.0, 1200.0])
    pan, tilt = _aimed(centre)
    rng = np.random.default_rng(1)
    readings = [(pan + 0.5 * k, tilt - 0.3 * k) for k in range(6)]
    views, truth = _views(centre, readings, rng)
    one = locate("P", views[:1], CAMERA, DOTS, TABLE)
    six = locate("P", views, CAMERA, DOTS, TABLE)
    assert six.radial_std_mm < 0.7 * one.radial_std_mm
    assert np.linalg.norm(six.xyz_mm - truth) < 3 * six.radial_std_mm


def test_the_axes_uncertainty_enters_the_positions():
    centre = np.array([-900.0, 100.0, 600.0])
    views, _ = _views(centre, [_aimed(centre)], np.random.default_rng(2))
    exact = locate("P", views, CAMERA, DOTS, TABLE)
    uncertain = locate("P", views, CAMERA, DOTS, CalibratedTurntable(
        TABLE.pan, TABLE.tilt, (0.01, 0.1), (0.01, 0.1), 0.003))
    assert uncertain.radial_std_mm > exact.radial_std_mm + 0.05


def test_the_intrinsics_uncertainty_enters_the_positions():
    from core.calibration.cameras import CameraIntrinsics
    from core.calibration.provenance import Provenance

    made = Provenance.new("a test", simulated=True)
    spread = CameraIntrinsics(name="main", model=CAMERA, focal_std_px=(0.5, 0.5),
                              principal_point_std_px=(0.3, 0.4), provenance=made).spread()
    assert [m.camera_matrix[0, 0] - CAMERA.camera_matrix[0, 0] for m in spread] == \
        pytest.approx([0.5, 0, 0])
    assert spread[2].camera_matrix[1, 2] - CAMERA.camera_matrix[1, 2] == pytest.approx(0.4)
    assert CameraIntrinsics(name="main", model=CAMERA, provenance=made).spread() == []
    centre = np.array([300.0, 0.0, 1400.0])
    views, _ = _views(centre, [_aimed(centre)], np.random.default_rng(8))
    plain = locate("P", views, CAMERA, DOTS, TABLE)
    spread_out = locate("P", views, CAMERA, DOTS, TABLE, spread)
    # at 1.4 m, half a pixel of focal length is 0.4 mm of depth, 0.3 and 0.4 px of
    # principal point 0.24 and 0.32 mm across
    expected = np.sqrt(plain.radial_std_mm**2 + (1400 / 1763)**2 * (0.5**2 + 0.3**2 + 0.4**2))
    assert spread_out.radial_std_mm == pytest.approx(expected, rel=0.15)


def test_the_circle_centre_bias_is_corrected():
    """Close and oblique: the ellipses' centres are off by a visible amount."""
    centre = np.array([150.0, 60.0, 400.0])
    pan, tilt = _aimed(centre)
    board = board_facing(DOTS, centre, [400, 0, 0])  # turned 44 deg away from the camera
    rng = np.random.default_rng(3)
    views = []
    for k, reading in enumerate([(pan, tilt), (pan + 2, tilt)]):
        in_camera = board.then(RIG.turntable.motion(*reading).inverse())
        assert sees(CAMERA, DOTS, in_camera)
        uv = CAMERA.project(in_camera.apply(DOTS.object_points()))
        # a dot detector finds the centres of the dots' images, not the images of their centres
        uv += ellipse_centre_bias_px(CAMERA.camera_matrix, in_camera.R, in_camera.t,
                                     DOTS.object_points()[:, :2], DOTS.dot_diameter_mm / 2)
        views.append(LocalizeView(f"{k}.png", "P", *reading, np.arange(DOTS.point_count),
                                  uv + rng.normal(0, 0.01, uv.shape)))
    truth = board.apply(DOTS.object_points().mean(axis=0))
    table = CalibratedTurntable(RIG.turntable.pan, RIG.turntable.tilt)
    found = locate("P", views, CAMERA, DOTS, table)
    assert found.circle_bias_px > 0.05  # large enough to matter here
    assert found.circle_bias_shift_mm > 0.01
    assert np.linalg.norm(found.xyz_mm - truth) < 0.3 * found.circle_bias_shift_mm


def test_a_single_axis_turntable():
    table = CalibratedTurntable(RIG.turntable.pan, None, reading_noise_deg=0.003)
    centre = np.array([-700.0, 0.0, -700.0])
    pan, _ = _aimed(centre)
    views, truth = _views(centre, [(pan, 0.0), (pan + 1.0, 0.0)], np.random.default_rng(4),
                          turntable=_PanOnly(RIG.turntable.pan))
    found = locate("P", views, CAMERA, DOTS, table)
    assert np.linalg.norm(found.xyz_mm - truth) < 0.1


class _PanOnly:
    """A turntable that turns about the pan axis only."""

    def __init__(self, pan):
        self.pan = pan

    def motion(self, pan_deg, tilt_deg):
        assert abs(tilt_deg) < 0.1
        return self.pan.motion(pan_deg)


def test_reference_distances(tmp_path):
    path = tmp_path / "distances.csv"
    path.write_text("from,to,distance_mm\nA,B,100.0\nA,C,50\n")
    references = read_reference_distances(path)
    positions = {name: LocatedPosition(np.array(xyz, float), np.eye(3) * 0.01)
                 for name, xyz in (("A", [0, 0, 0]), ("B", [100.2, 0, 0]), ("C", [0, 49.9, 0]))}
    located = LocalizationSection(positions=positions,
                                  provenance=Provenance.new("test", simulated=False))
    rows = reference_comparison(located, references)
    assert [r.error_mm for r in rows] == pytest.approx([0.2, -0.1])
    assert rows[0].std_mm == pytest.approx(np.sqrt(0.02))  # independent
    # with their joint covariance: A and B share most of their error along x
    joint = np.eye(9) * 0.01
    joint[0, 3] = joint[3, 0] = 0.008
    names = tuple(f"{n}.{axis}" for n in "ABC" for axis in "xyz")
    shared = replace(located, covariance=NamedCovariance(names, joint))
    assert reference_comparison(shared, references)[0].std_mm == pytest.approx(
        np.sqrt(0.02 - 2 * 0.008))
    with pytest.raises(InputError, match="D of the reference file were never measured"):
        reference_comparison(located, references + [ReferenceDistance("A", "D", 1.0)])
    path.write_text("from,to,length\nA,B,1\n")
    with pytest.raises(InputError, match="missing: distance_mm"):
        read_reference_distances(path)
    path.write_text("from,to,distance_mm\nA,B,far\n")
    with pytest.raises(InputError, match="distances.csv:2"):
        read_reference_distances(path)
    with pytest.raises(InputError, match="file not found"):
        read_reference_distances(tmp_path / "missing.csv")


def test_rotvis_localize_on_rendered_images(tmp_path, capsys, rendered, shared_detections):
    """The twin's localize scenario through `rotvis localize` and `rotvis batch`: the
    positions CSV, the reference table, a corrupt frame skipped, no axes refused."""
    import csv

    import yaml

    from app.cli.main import main
    from tests.conftest import copied

    folder = copied(rendered("localize", 3), tmp_path)
    truth = yaml.safe_load((folder / "truth.yaml").read_text())
    calibration = tmp_path / "calibration.yaml"
    table = dict(truth["turntable"])
    for name in ("pan", "tilt"):
        table[name] = {**table[name], "direction_std_deg": 0.002, "point_std_mm": 0.01}
    table["calibrated_range_deg"] = {"tilt": [-10.0, 10.0]}  # some frames look higher
    calibration.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        "main": truth["cameras"]["main"]}, "turntable": table}))
    real = truth["localization"]["positions"]
    reference = tmp_path / "distances.csv"
    reference.write_text("from,to,distance_mm\n" + "".join(
        f"P01,{name},{np.linalg.norm(np.subtract(real[name]['xyz'], real['P01']['xyz'])):.3f}\n"
        for name in ("P04", "P07", "P10")))
    broken = sorted((folder / "img").glob("*.png"))[3]
    broken.write_bytes(broken.read_bytes()[:200])  # a truncated file: skipped, listed
    out = tmp_path / "positions.csv"
    assert main(["localize", str(folder), "--calib", str(calibration), "-o", str(out),
                 "--reference", str(reference), "-q"]) == 0
    printed = capsys.readouterr()
    assert broken.name in printed.err and "against the reference distances" in printed.out
    assert "is outside the range the axes were calibrated over (-10 to 10 deg)" in printed.err
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert list(rows[0]) == ["position", "x_mm", "y_mm", "z_mm", "radial_std_mm", "frames",
                             "rms_px"]
    assert len(rows) == 12 and sorted(int(r["frames"]) for r in rows)[:2] == [1, 2]
    errors = [np.linalg.norm([float(r[k]) - v for k, v in zip(("x_mm", "y_mm", "z_mm"),
                                                                real[r["position"]]["xyz"],
                                                                strict=True)]) for r in rows]
    assert np.mean(errors) < 0.1 and np.max(errors) < 0.3
    compared = list(csv.DictReader((tmp_path / "positions_reference.csv").read_text()
                                   .splitlines()))
    assert len(compared) == 3 and all(abs(float(r["error_mm"])) < 0.3 for r in compared)
    # the batch step writes the localization section of calibration.yaml
    merged = tmp_path / "merged.yaml"
    assert main(["batch", str(folder), "--calib", str(calibration), "-o", str(merged),
                 "-q"]) == 0
    assert set(yaml.safe_load(merged.read_text())["localization"]["positions"]) == set(real)
    # without axes: one line, nothing written
    bare = tmp_path / "bare.yaml"
    bare.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        "main": truth["cameras"]["main"]}}))
    capsys.readouterr()
    assert main(["localize", str(folder), "--calib", str(bare), "-o",
                 str(tmp_path / "none.csv"), "-q"]) == 2
    assert "no turntable axes" in capsys.readouterr().err
    assert not (tmp_path / "none.csv").exists()
