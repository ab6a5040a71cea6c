"""Detection and intrinsics on real photographs (../shared/data), against plain OpenCV
(`benchmarks/real_photographs.py`: findChessboardCorners or findCirclesGrid,
cornerSubPix 5 x 5, calibrateCamera, and OpenCV's other pipelines, SB with and without
its accuracy flag, circle grids with and without clustering; that script prints the
README's table).
"""

from __future__ import annotations

import cv2
import numpy as np
import pytest
import yaml

from app.cli.main import main
from benchmarks.real_photographs import (
    LEFT,
    SETS,
    TABLE,
    WIDE_ANGLE_START,
    best_reference,
    comparison,
    measure,
    pipelines,
    plain_opencv_points,
    reference_calibration,
)
from core.detection.images import detect_file
from core.geometry.targets import Target
from tests.conftest import write_manifest


def run_intrinsics(manifest, tmp_path, *options):
    tmp_path.mkdir(exist_ok=True)
    out = tmp_path / "calibration.yaml"
    assert main(["intrinsics", str(manifest), "-o", str(out), "-q", *options]) == 0
    return yaml.safe_load(out.read_text())["cameras"]


@pytest.mark.parametrize("folder", sorted(SETS))
def test_detects_wherever_plain_opencv_does(shared_data, folder):
    """Every image that any of plain OpenCV's pipelines finds the target in, rotvis finds
    it in too, and every corner with a sigma scale (1 for a clean saddle, at least 1)."""
    target = Target.from_spec(SETS[folder], folder)
    images = sorted((shared_data / folder).rglob("*.jpg"))
    assert images
    for path in images:
        reference, _ = plain_opencv_points(path, target)
        ours = detect_file(path, target)
        others = [name for name, finder in pipelines(target).items()
                  if plain_opencv_points(path, target, finder)[0] is not None]
        if reference is not None or others:
            assert ours.found, f"{path.name} (found by {others}): {ours.reason}"
        if reference is not None:
            # same points in the same order: within a pixel of plain OpenCV's
            assert np.median(np.linalg.norm(ours.points_px - reference, axis=1)) < 0.5
        if ours.found:
            assert ours.sigma_scale.shape == ours.ids.shape and ours.sigma_scale.min() >= 1
        else:
            assert ours.reason, "a failure must say why"


# Where rotvis is measured further from the best plain OpenCV pipeline than its sigma:
# not reached, and said so (the test fails the day it is)
APART = {
    "opencv-chessboard-left (9x6)": "fx and fy 1.23 and 1.10 of rotvis's sigma (0.54, 0.59 "
    "px) above findChessboardCorners + cornerSubPix 5x5's (+0.12 %); 1.30 and 1.16 before "
    "the refinement's fallbacks (6 corners of 5 views take them); rotvis's RMS 0.163 px, "
    "OpenCV's 0.195; on 20 seeded twins of this set (benchmarks/opencv_agreement.py) "
    "rotvis is 0.55 of its sigma from the truth (RMS), every OpenCV pipeline 2.0 to 2.4, "
    "and rotvis over one sigma from the best one in 65 % of them",
    "boofcv-bumblebee2 left (6x4)": "fy 1.02 of rotvis's sigma (6.4 px) below "
    "findChessboardCorners + cornerSubPix 5x5's, fx 0.94, the same before the fallbacks "
    "(no corner of these 3 views takes them); rotvis's RMS 0.076 px, OpenCV's 0.084",
}


@pytest.mark.parametrize("row", [
    pytest.param(row, id=row.label, marks=[pytest.mark.xfail(strict=True,
                                                             reason=APART[row.label])]
                 if row.label in APART else []) for row in TABLE])
def test_keeps_as_many_views_as_the_best_opencv_and_agrees_within_sigma(shared_data, row):
    """rotvis keeps at least as many views as the best of plain OpenCV's pipelines (most
    views, then lowest RMS) and its fx, fy, cx, cy are within the sigma rotvis prints of
    that pipeline's."""
    images = sorted((shared_data / row.folder).glob(row.pattern))
    assert images, f"no {row.pattern} in {row.folder}"
    camera, references = measure(images, SETS[row.folder], row.options, row.flags)
    best = best_reference(references)
    assert camera["views_used"] >= best.views, best.name
    apart = comparison(camera, best, bool(row.flags & cv2.CALIB_FIX_PRINCIPAL_POINT))
    assert all(abs(v) <= 1.0 for v in apart.values()), (best.name, apart)


def test_opencv_left_matches_reference(shared_data, photo_set, tmp_path):
    manifest = photo_set("opencv-chessboard-left", LEFT)
    camera = run_intrinsics(manifest, tmp_path)["main"]
    k = np.array(camera["camera_matrix"])
    target = Target.from_spec(LEFT, "left")
    _, ref, _, _ = reference_calibration(sorted((shared_data / "opencv-chessboard-left")
                                             .glob("*.jpg")), target)
    assert abs(k[0, 0] / ref[0, 0] - 1) < 0.005 and abs(k[1, 1] / ref[1, 1] - 1) < 0.005
    assert abs(k[0, 2] - ref[0, 2]) < 2 and abs(k[1, 2] - ref[1, 2]) < 2
    assert camera["rms_px"] < 0.5
    assert camera["views_used"] == 13
    assert all(s > 0 for s in camera["focal_std_px"] + camera["principal_point_std_px"])


def test_outlier_view_is_rejected_and_reported(shared_data, tmp_path, capsys):
    """A view whose corners are off (left02 with its corners moved) is found and dropped."""
    source = sorted((shared_data / "opencv-chessboard-left").glob("*.jpg"))
    frames = [{"image": str(p), "camera": "main", "target": "board", "role": "intrinsics"}
              for p in source]
    # a wrong board description for one image: a 9x6 board whose grid is mirrored left-right
    gray = cv2.imread(str(source[1]), cv2.IMREAD_GRAYSCALE)
    warped = cv2.warpPerspective(gray, np.array([[1, 0.08, 0], [0.06, 1, 0], [1e-4, 2e-4, 1]]),
                                 gray.shape[::-1])
    bad = tmp_path / "skewed.png"
    cv2.imwrite(str(bad), warped)
    frames.append({"image": str(bad), "camera": "main", "target": "board", "role": "intrinsics"})
    manifest = write_manifest(tmp_path / "set", {"board": LEFT}, frames)
    camera = run_intrinsics(manifest, tmp_path, "--allow-outside")["main"]
    assert str(bad) in camera["rejected_views"]
    assert camera["rejected_views"][str(bad)] > 1.0
    err = capsys.readouterr().err
    assert "rejected as an outlier" in err
    assert "14 file(s) outside the set's folder were read, as allowed (--allow-outside)" in err


def test_symmetric_circle_grid(shared_data, photo_set, tmp_path):
    """Two views only: the principal point is fixed, and fx agrees to 1 % with plain OpenCV."""
    spec = SETS["boofcv-sony-circlegrid-symmetric"]
    camera = run_intrinsics(photo_set("boofcv-sony-circlegrid-symmetric", spec), tmp_path,
                            "--fix-principal-point")["main"]
    _, ref, _, _ = reference_calibration(sorted((shared_data / "boofcv-sony-circlegrid-symmetric")
                                             .glob("*.jpg")), Target.from_spec(spec, "s"),
                                      cv2.CALIB_FIX_PRINCIPAL_POINT)
    k = np.array(camera["camera_matrix"])
    assert abs(k[0, 0] / ref[0, 0] - 1) < 0.01
    assert camera["rms_px"] < 0.5


def test_asymmetric_circle_grid(shared_data, photo_set, tmp_path):
    """Three views of 20 dots: fx within 0.5 %, principal point within 2 px of plain OpenCV."""
    spec = SETS["boofcv-sony-circlegrid-asymmetric"]
    camera = run_intrinsics(photo_set("boofcv-sony-circlegrid-asymmetric", spec), tmp_path)["main"]
    _, ref, _, _ = reference_calibration(sorted((shared_data / "boofcv-sony-circlegrid-asymmetric")
                                             .glob("*.jpg")), Target.from_spec(spec, "a"))
    k = np.array(camera["camera_matrix"])
    assert abs(k[0, 0] / ref[0, 0] - 1) < 0.005
    assert abs(k[0, 2] - ref[0, 2]) < 2 and abs(k[1, 2] - ref[1, 2]) < 2
    assert camera["rms_px"] < 0.5


def test_partly_visible_boards_and_odd_sizes(shared_data, photo_set, tmp_path, capsys):
    """Udacity: boards cut by the frame are reported, the 1281x721 image is not mixed in."""
    camera = run_intrinsics(photo_set("udacity-carnd-camera-cal", LEFT), tmp_path)["main"]
    err = capsys.readouterr().err
    assert camera["image_size"] == [1280, 720]
    assert "calibration1.jpg: no 9x6 chessboard found" in err
    assert "calibration7.jpg: image size 1281x721 differs" in err
    assert camera["views_used"] == 3


def test_fisheye_needs_the_rational_model(shared_data, photo_set, tmp_path):
    """The standard model leaves pixels of error; the rational one fits to half a pixel.

    Plain OpenCV's rational calibration from its default start stalls at 3.7 px on
    these images; from a start of its own (f 0.4 times the image's long side, the
    principal point at the centre: the usual guess for a wide-angle lens, not rotvis's
    result) it fits to half a pixel too, and agrees within 1 % in fx and fy."""
    spec = SETS["boofcv-fisheye-chessboard"]
    manifest = photo_set("boofcv-fisheye-chessboard", spec)
    standard = run_intrinsics(manifest, tmp_path / "s", "--keep-outliers")["main"]
    rational = run_intrinsics(manifest, tmp_path / "r", "--model", "rational",
                              "--keep-outliers")["main"]
    assert standard["rms_px"] > 1.5
    assert rational["rms_px"] < 0.6
    assert len(rational["dist_coeffs"]) == 8
    k = np.array(rational["camera_matrix"])
    images = sorted((shared_data / "boofcv-fisheye-chessboard").glob("*.jpg"))
    target = Target.from_spec(spec, "f")
    stalled, *_ = reference_calibration(images, target, cv2.CALIB_RATIONAL_MODEL)
    width, height = rational["image_size"]
    f = WIDE_ANGLE_START * max(width, height)
    start = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]])
    rms, ref, _, _ = reference_calibration(images, target, cv2.CALIB_RATIONAL_MODEL, start)
    assert stalled > 1.5 and rms < 0.6
    assert abs(k[0, 0] / ref[0, 0] - 1) < 0.01 and abs(k[1, 1] / ref[1, 1] - 1) < 0.01


def test_three_cameras_in_one_set(shared_data, tmp_path):
    """The trinocular rig: one image set, three cameras, each calibrated on its own.

    Four views each: fx within 0.5 % and the principal point within 5 px of plain
    OpenCV (its standard deviation here is 3 to 4 px, so 2 px is not resolvable)."""
    spec = SETS["boofcv-trinocular-ecocheck"]
    folder = shared_data / "boofcv-trinocular-ecocheck"
    frames = [{"image": str(p), "camera": p.parent.name, "target": "board", "role": "intrinsics"}
              for p in sorted(folder.rglob("*.jpg"))]
    manifest = write_manifest(tmp_path / "set", {"board": spec}, frames)
    out = tmp_path / "calibration.yaml"
    assert main(["batch", str(manifest), "-o", str(out), "-q", "--allow-outside"]) == 0
    cameras = yaml.safe_load(out.read_text())["cameras"]
    assert sorted(cameras) == ["left", "middle", "right"]
    for name, camera in cameras.items():
        _, ref, _, _ = reference_calibration(sorted((folder / name).glob("*.jpg")),
                                          Target.from_spec(spec, name))
        k = np.array(camera["camera_matrix"])
        assert abs(k[0, 0] / ref[0, 0] - 1) < 0.005, name
        assert abs(k[0, 2] - ref[0, 2]) < 5 and abs(k[1, 2] - ref[1, 2]) < 5, name
        assert camera["rms_px"] < 0.3
