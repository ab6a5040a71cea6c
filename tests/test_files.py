"""Image-set manifests, calibration files and exports: round trips and bad input."""

from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from core.calibration.document import calibration_from_document, load_calibration
from core.errors import InputError, SchemaError
from core.files import write_with
from core.formats.export import export_camera, ros_camera_info
from core.formats.imageset import load_imageset
from tests.conftest import write_manifest

BOARD = {"type": "chessboard", "grid": [9, 6], "spacing_mm": 25.0}
CAMERA = {
    "image_size": [1280, 1024],
    "camera_matrix": [[1700.5, 0, 641.2], [0, 1701.5, 511.9], [0, 0, 1]],
    "dist_coeffs": [-0.21, 0.13, 0.001, -0.0005, 0.02],
    "rms_px": 0.05,
}


def _calibration(cameras: dict):
    """A calibration holding `cameras` (name: entry as calibration.yaml writes it)."""
    return calibration_from_document({"rotvis_calibration": 1, "cameras": cameras}, "test",
                                     None)


def _frames():
    return [{"image": "img/a.png", "camera": "main", "target": "board", "role": "intrinsics"},
            {"image": "img/b.png", "camera": "aux1", "target": "board", "role": "axis-pan",
             "pan_deg": 17.0, "tilt_deg": 0.0, "shot": 117}]


def test_imageset_round_trip(tmp_path):
    path = write_manifest(tmp_path, {"board": BOARD}, _frames(),
                          cameras={"main": {}, "aux1": {"intrinsics": "aux1.yaml"}})
    first = load_imageset(path)
    assert first.frames[1].pan_deg == 17.0 and first.frames[1].shot == 117
    assert first.cameras["aux1"].intrinsics == "aux1.yaml"
    again = load_imageset(first.save(tmp_path / "copy.yaml"))
    assert again.frames == first.frames and again.targets == first.targets
    assert load_imageset(tmp_path).frames == first.frames  # the folder works as well


@pytest.mark.parametrize("change, words, where", [
    (lambda d: d["frames"][1].update(camera="aux9"), "unknown camera 'aux9'", "frames[1]"),
    (lambda d: d["frames"][0].update(target="dots"), "unknown target 'dots'", "frames[0]"),
    (lambda d: d["frames"][0].update(role="selfie"), "unknown role", "frames[0]"),
    (lambda d: d["frames"][1].update(pan_deg="ten"), "pan_deg must be a finite number",
     "frames[1]"),
    (lambda d: d["frames"][0].update(colour="red"), "unknown key(s) colour", "frames[0]"),
    (lambda d: d.update(rotvis_imageset=7), "newer rotvis", ""),
    (lambda d: d.pop("rotvis_imageset"), "not a rotvis image set", ""),
    (lambda d: d["targets"]["board"].update(grid=[9]), "grid must be", "targets.board"),
])
def test_bad_manifests_say_what_and_where(tmp_path, change, words, where):
    doc = {"rotvis_imageset": 1, "targets": {"board": dict(BOARD)},
           "cameras": {"main": {}, "aux1": {}}, "frames": _frames()}
    change(doc)
    path = tmp_path / "imageset.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(InputError) as err:
        load_imageset(path)
    assert words in str(err.value)
    assert str(path) in str(err.value) and where in str(err.value)


def test_manifest_that_is_not_yaml(tmp_path):
    path = tmp_path / "imageset.yaml"
    path.write_text("rotvis_imageset: 1\nframes: [unclosed\n")
    with pytest.raises(SchemaError, match="not valid YAML"):
        load_imageset(path)


def test_missing_manifest(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_imageset(tmp_path / "nothing.yaml")


@pytest.mark.parametrize("text, words", [
    ("%YAML 1.2\n---\nros_camera_info: {}\n", "not a rotvis calibration file"),
    ("rotvis_calibration: 99\n", "newer rotvis"),
    ("cameras: [oops\n", "not valid YAML"),
])
def test_calibration_of_another_program_or_version(tmp_path, text, words):
    path = tmp_path / "calibration.yaml"
    path.write_text(text)
    with pytest.raises(SchemaError, match=words):
        load_calibration(path)


def test_a_failed_write_leaves_no_file(tmp_path):
    def broken_writer(tmp):
        with open(tmp, "w") as f:
            f.write("half of it")
        raise OSError("disk full")

    with pytest.raises(OSError):
        write_with(tmp_path / "out.yaml", broken_writer)
    assert list(tmp_path.iterdir()) == []


def test_opencv_export_loads_with_filestorage(tmp_path):
    out = tmp_path / "main.yaml"
    export_camera(_calibration({"main": CAMERA}), "main", "opencv", out)
    fs = cv2.FileStorage(str(out), cv2.FILE_STORAGE_READ)
    np.testing.assert_allclose(fs.getNode("camera_matrix").mat(), CAMERA["camera_matrix"])
    np.testing.assert_allclose(fs.getNode("distortion_coefficients").mat().ravel(),
                               CAMERA["dist_coeffs"])
    assert int(fs.getNode("image_width").real()) == 1280
    assert int(fs.getNode("image_height").real()) == 1024
    fs.release()


def test_ros_camera_info(tmp_path):
    out = tmp_path / "main_ros.yaml"
    export_camera(_calibration({"main": CAMERA}), "main", "ros", out)
    info = yaml.safe_load(out.read_text())
    assert info["distortion_model"] == "plumb_bob"
    assert info["camera_matrix"]["data"][0] == 1700.5
    assert info["projection_matrix"]["cols"] == 4 and len(info["projection_matrix"]["data"]) == 12
    assert info["rectification_matrix"]["data"] == np.eye(3).ravel().tolist()
    rational = _calibration({"c": {**CAMERA, "dist_coeffs": [0.1] * 8}}).cameras["c"].model
    assert ros_camera_info(rational, "c")["distortion_model"] == "rational_polynomial"


def test_export_of_a_camera_without_intrinsics(tmp_path):
    with pytest.raises(InputError, match="no intrinsics"):
        export_camera(_calibration({"main": CAMERA}), "aux2", "ros", tmp_path / "x.yaml")
    assert not (tmp_path / "x.yaml").exists()


def test_written_files_get_the_usual_permissions(tmp_path):
    import os
    import stat

    from core.files import write_atomically

    path = tmp_path / "out.yaml"
    write_atomically(path, "a: 1\n")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~mask


@pytest.mark.parametrize("image", ["/etc/passwd", "../elsewhere.png", "link.png"])
def test_a_manifest_names_only_its_own_files(tmp_path, image):
    """An absolute path, a `..` or a link out of the set's folder is refused on load
    (it read /etc/shadow through a link), unless allowed; then the set names them."""
    (tmp_path / "elsewhere.png").write_bytes(b"x")
    folder = tmp_path / "set"
    folder.mkdir()
    (folder / "link.png").symlink_to("/etc/hostname")
    frames = _frames()
    frames[1]["image"] = image
    write_manifest(folder, {"board": BOARD}, frames)
    with pytest.raises(InputError) as err:
        load_imageset(folder)
    assert f"frames[1]: {image} is outside the set's folder" in str(err.value)
    assert "--allow-outside" in str(err.value)
    assert load_imageset(folder, allow_outside=True).outside == (image,)


def test_a_link_inside_the_folder_is_the_folders(tmp_path):
    folder = tmp_path / "set"
    (folder / "img").mkdir(parents=True)
    (folder / "img" / "a.png").write_bytes(b"x")
    (folder / "same.png").symlink_to(folder / "img" / "a.png")
    frames = _frames()
    frames[0]["image"] = "same.png"
    write_manifest(folder, {"board": BOARD}, frames)
    assert load_imageset(folder).outside == ()


def test_only_regular_files_are_read(tmp_path):
    """/dev/zero read without end, a FIFO blocked for ever: both are refused at once."""
    import os

    from core.detection.images import detect_file
    from core.files import MOST_TEXT_BYTES, read_regular, read_text
    from core.geometry.targets import Target

    fifo = tmp_path / "fifo.png"
    os.mkfifo(fifo)
    board = Target.from_spec(BOARD, "board")
    for path, kind in ((fifo, "a FIFO"), ("/dev/zero", "a character device"),
                       (tmp_path, "a folder")):
        found = detect_file(path, board)
        assert not found.found and found.reason.startswith("cannot read the file (")
        assert kind in found.reason or "directory" in found.reason.lower()
    with pytest.raises(InputError, match="not a regular file but a FIFO"):
        read_text(fifo)
    big = tmp_path / "big.yaml"
    with open(big, "wb") as f:
        f.truncate(MOST_TEXT_BYTES + 1)
    with pytest.raises(OSError, match="over the 256 MiB rotvis reads"):
        read_regular(big, MOST_TEXT_BYTES)


@pytest.mark.skipif(not Path("/proc/self/status").is_file(), reason="needs Linux's /proc")
def test_a_file_larger_than_its_size_said_is_read_whole():
    """A file that grew after its size was looked at is read to its end, up to the limit:
    /proc's files say they hold nothing and give their content when read."""
    from core.files import read_regular

    assert Path("/proc/self/status").stat().st_size == 0
    data = read_regular("/proc/self/status", 1 << 20)
    assert data.startswith(b"Name:") and data.endswith(b"\n") and len(data) > 200
    with pytest.raises(OSError, match="grew over the 0 MiB rotvis reads while being read"):
        read_regular("/proc/self/status", 100)
