"""Every number and file a user gives is checked, and the answer names what is wrong: one
line `rotvis: error: WHAT (WHERE)` with exit status 2, never a traceback, a NaN result
or the machine's memory taken; many warnings of one kind are summed up after a few.

Each test runs `rotvis` (python -m app) in a subprocess, as a user does."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.conftest import copied, write_manifest

BOARD = {"type": "chessboard", "grid": [9, 6], "spacing_mm": 1.0}


def rotvis(*args, cwd: Path | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "app", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def refused(done: subprocess.CompletedProcess, *words: str) -> str:
    """The one error line of a command refused as bad input (exit 2), which says `words`."""
    assert done.returncode == 2, (done.stdout, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rotvis: error: "), done.stderr
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


# --- item 4: numbers past any range --------------------------------------------------------

def _sequence(path: Path, pan_deg) -> Path:
    path.write_text(yaml.safe_dump({
        "rotvis_sequence": 1, "turntable": {"driver": "sim", "axes": {"pan": "pan"}},
        "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
        "cameras": {"main": {"backend": "twin", "target": "wall"}},
        "shots": [{"role": "offset", "target": "wall", "cameras": ["main"],
                   "pan_deg": pan_deg}]}))
    return path


def test_a_sweep_past_any_range_is_refused_before_anything_moves(tmp_path):
    sequence = _sequence(tmp_path / "seq.yaml", {"from": -1e308, "to": 1e308, "step": 1})
    refused(rotvis("acquire", sequence, "-o", tmp_path / "set"), "seq.yaml: shots[0].pan_deg",
            "more than 10000 angles")
    assert not (tmp_path / "set" / "imageset.yaml").exists()


def test_angles_past_the_controllers_limits_are_refused_before_the_first_shot(tmp_path):
    sequence = _sequence(tmp_path / "seq.yaml", {"from": 0, "to": 1e6, "step": 1000})
    refused(rotvis("acquire", sequence, "-o", tmp_path / "set"),
            "axis pan: 1000 deg is past its limits (-180 to 180 deg); nothing moved")
    assert not (tmp_path / "set" / "imageset.yaml").exists()


@pytest.mark.parametrize("grid, words", [
    ("100000x100000", "at most 1000 points a side"),
    ("500x500", "ISO 2A0 (1189 x 1682 mm"),
])
def test_a_pattern_larger_than_the_largest_page_is_refused_at_once(tmp_path, grid, words):
    done = rotvis("pattern", "--type", "chessboard", "--grid", grid, "--spacing", "15", "-o",
                  tmp_path / "board.svg", timeout=30)
    refused(done, words)
    assert not list(tmp_path.iterdir())


# --- item 15: non-finite numbers -----------------------------------------------------------

@pytest.mark.parametrize("args, words", [
    (["plan", "offset", "--accuracy-mm", "nan"], "argument --accuracy-mm: must be a finite "
     "number above 0, not 'nan'"),
    (["plan", "offset", "--accuracy-mm", "0.1", "--distance-mm", "inf"], "--distance-mm"),
    (["device", "move", "--driver", "sim", "--port", "x", "--axis", "pan", "--to", "nan"],
     "argument --to: must be a finite number"),
    (["simulate", "offset", "-o", "out", "--blur", "1e9"], "from 0 to 50"),
    (["simulate", "offset", "-o", "out", "--sweep=-1e308:1e308:1"], "--sweep: more than"),
    (["pattern", "--type", "chessboard", "--grid", "9x6", "--spacing", "nan", "-o", "b.svg"],
     "argument --spacing"),
    (["batch", "set", "-o", "c.yaml", "--workers", "0"], "argument --workers"),
])
def test_options_take_finite_numbers_within_their_range(tmp_path, args, words):
    refused(rotvis(*args, cwd=tmp_path, timeout=60), words)
    assert not list(tmp_path.iterdir())


def test_a_reference_distance_that_is_not_finite_names_its_line(tmp_path):
    reference = tmp_path / "distances.csv"
    reference.write_text("from,to,distance_mm\nA,B,1000.0\nB,C,nan\n")
    refused(rotvis("localize", tmp_path / "set", "-o", tmp_path / "positions.csv",
                   "--reference", reference), "distances.csv:3: distance_mm: must be a finite "
                                             "number above 0, not 'nan'")
    assert not (tmp_path / "positions.csv").exists()


def test_offset_pairs_refuse_a_number_that_is_not_finite(tmp_path):
    pairs = tmp_path / "pairs.csv"
    pairs.write_text("u1_before,v1_before,u2_before,v2_before,u1_after,v1_after,u2_after,"
                     "v2_after,distance_mm\n600,500,700,500,610,500,710,500,inf\n")
    refused(rotvis("offset-pairs", pairs, "--fx", "1700", "--fy", "1700", "--cx", "612",
                   "--cy", "512", "--angle", "5"), "pairs.csv:2: distance_mm")


@pytest.mark.parametrize("spoil, words", [
    (lambda doc: doc.update(settle_s=float("nan")), "settle_s: must be a finite number"),
    (lambda doc: doc.update(settle_s=1e300), "from 0 to 3600"),
    (lambda doc: doc["targets"]["wall"].update(grid=[11, 10 ** 9]), "too large"),
])
def test_numbers_in_a_sequence_file_are_checked_when_it_is_read(tmp_path, spoil, words):
    sequence = _sequence(tmp_path / "seq.yaml", 0)
    doc = yaml.safe_load(sequence.read_text())
    spoil(doc)
    sequence.write_text(yaml.safe_dump(doc))
    refused(rotvis("acquire", sequence, "-o", tmp_path / "set"), words)


# --- item 16: many warnings of one kind ----------------------------------------------------

def test_thousands_of_missing_images_are_a_few_warning_lines(tmp_path, shared_data):
    folder = tmp_path / "set"
    (folder / "img").mkdir(parents=True)
    frames = []
    for image in sorted((shared_data / "opencv-chessboard-left").glob("*.jpg")):
        shutil.copy(image, folder / "img" / image.name)
        frames.append({"image": f"img/{image.name}", "camera": "main", "target": "board",
                       "role": "intrinsics"})
    frames += [{"image": f"img/gone{k:04d}.png", "camera": "main", "target": "board",
                "role": "intrinsics"} for k in range(2000)]
    write_manifest(folder, {"board": BOARD}, frames)
    done = rotvis("intrinsics", folder, "-o", tmp_path / "calibration.yaml", "-q",
                  cwd=folder, timeout=600)  # the images named as the manifest does
    assert done.returncode == 0, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) <= 10, lines[:20]
    assert "rotvis: warning: img/gone0000.png: file not found" in lines
    assert ("rotvis: warning: 1997 more like these (file not found): "
            "img/gone0003.png, img/gone0004.png, img/gone0005.png, ...") in lines


# --- items 8 and 12: a calibration given with --calib --------------------------------------

MAIN = {"image_size": [1224, 1025], "dist_coeffs": [-0.0476, 0.2805, -0.0015, 0.0016, 0.0],
        "camera_matrix": [[1763.25, 0, 629.74], [0, 1764.13, 489.04], [0, 0, 1]]}


def _calibration(path: Path, cameras: dict) -> Path:
    path.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": cameras}))
    return path


def test_a_calibration_that_is_broken_yaml_names_its_line(tmp_path):
    broken = tmp_path / "calibration.yaml"
    broken.write_text("rotvis_calibration: 2\ncameras:\n  main: {image_size: [640, 480]\n"
                      "  aux1: {}\n")
    refused(rotvis("plan", "offset", "--accuracy-mm", "0.1", "--calib", broken),
            f"{broken}:4: not valid YAML")


@pytest.mark.parametrize("change, words", [
    (lambda c: c["dist_coeffs"].__setitem__(0, 1e6), "its distortion (k1 = 1e+06) puts the "
     "image's corners"),
    (lambda c: c["dist_coeffs"].__setitem__(0, -1e6), "its distortion (k1 = -1e+06) turns "
     "back before the image's corners"),
    (lambda c: c["camera_matrix"][0].__setitem__(2, 99999), "its principal point (99999, "
     "489.04) px is far outside its 1224 × 1025 px image"),
])
def test_intrinsics_that_cannot_be_are_named_with_their_file(tmp_path, change, words):
    camera = yaml.safe_load(yaml.safe_dump(MAIN))
    change(camera)
    given = _calibration(tmp_path / "lens.yaml", {"main": camera})
    refused(rotvis("plan", "offset", "--accuracy-mm", "0.1", "--calib", given),
            f"{given}: camera main: ", words)


def test_a_calibration_whose_cameras_are_named_otherwise_says_which_it_has(tmp_path):
    folder = tmp_path / "set"
    write_manifest(folder, {"wall": BOARD}, [
        {"image": f"img/offset_{k}.png", "camera": "main", "target": "wall",
         "role": "offset", "shot": k, "pan_deg": float(k)} for k in range(5)])
    given = _calibration(tmp_path / "cam0.yaml", {"cam0": MAIN})
    refused(rotvis("offset", folder, "-o", tmp_path / "c.yaml", "--calib", given, "-q"),
            f"{given}: holds the intrinsics of camera(s) cam0, and none of the image set's "
            "(main)")
    assert not (tmp_path / "c.yaml").exists()


# --- item 9: a sweep's readings that the images contradict, every one of them --------------

@pytest.mark.parametrize("reading, words", [
    (lambda deg: 0.0, "all read pan_deg 0, and their images show the board turning by up "
     "to 18.0 deg: the readings are all one angle"),
    (lambda deg: math.radians(deg), "the readings look like radians"),
])
def test_sweep_readings_all_one_angle_or_in_radians_say_so(rendered, shared_detections, tmp_path,
                                                         reading, words):
    folder = copied(rendered("offset", 3, sweep_deg=(-9.0, 9.0, 1.5)), tmp_path)  # shared
    manifest = folder / "imageset.yaml"
    doc = yaml.safe_load(manifest.read_text())
    for frame in doc["frames"]:
        frame["pan_deg"] = reading(frame["pan_deg"])
    manifest.write_text(yaml.safe_dump(doc))
    line = refused(rotvis("offset", folder, "-o", tmp_path / "c.yaml", "--calib",
                          folder / "truth.yaml", "-q", cwd=folder, timeout=600),
                   "the offset frames of camera main (img/offset_main_000.png, "
                   "img/offset_main_001.png, img/offset_main_002.png and 10 more)", words)
    assert "covers" not in line and not (tmp_path / "c.yaml").exists()


def test_a_rig_description_with_a_reading_noise_that_is_not_finite_is_refused(rendered,
                                                                             tmp_path):
    rig = yaml.safe_load((rendered("offset", 3, sweep_deg=(-9.0, 9.0, 1.5)) / "rig.yaml")
                         .read_text())
    rig["turntable"]["reading_noise_deg"] = float("nan")
    (tmp_path / "rig.yaml").write_text(yaml.safe_dump(rig))
    refused(rotvis("simulate", "offset", "-o", tmp_path / "set", "--rig", tmp_path / "rig.yaml"),
            "rig.yaml: turntable.reading_noise_deg: must be a finite number from 0 to 180, "
            "not nan")
    assert not (tmp_path / "set").exists()

