"""Calibrations made elsewhere brought in: OpenCV FileStorage (one camera, a rig), ROS
camera_info and Kalibr camchain files, each written by its own writer from the twin's
true intrinsics and rig, read back through the one entry point that reads `--calib`,
every number compared; a step run from the command line on imported intrinsics; the
refusals, each one line; the desktop application's import."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
import yaml

from app.cli.main import main
from core.calibration.document import load_calibration, save_calibration
from core.errors import InputError
from core.formats.foreign import recognise
from core.formats.given import read_given_calibration
from core.formats.imageset import load_imageset
from core.geometry.kinematics import Pose
from core.pipeline.batch import supplied_calibration
from core.twin.rig import default_rig
from tests.conftest import write_manifest

TWIN = default_rig()
NAMES = ("main", "aux1", "aux2", "aux3", "aux4")
EXACT = 1e-9
BOARD = {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15.0}


def model(name: str):
    return TWIN.cameras[name].model


def in_world(name: str) -> Pose:
    """Camera `name` in the world at pan = tilt = 0."""
    return TWIN.camera_in_world(name)


def true_in(name: str, reference: str) -> Pose:
    """Camera `name` in camera `reference`, at pan = tilt = 0."""
    return in_world(name).then(in_world(reference).inverse())


def assert_camera(found, name: str, dist_count: int | None = None) -> None:
    """Camera `found`'s intrinsics are the twin's `name`'s, to 1e-9, with no one-sigma."""
    real = model(name)
    count = dist_count or real.dist_coeffs.size
    assert found.model.image_size == real.image_size
    np.testing.assert_allclose(found.model.camera_matrix, real.camera_matrix, rtol=0,
                               atol=EXACT)
    np.testing.assert_allclose(found.model.dist_coeffs, real.dist_coeffs[:count], rtol=0,
                               atol=EXACT)
    assert found.focal_std_px is None and found.principal_point_std_px is None
    assert found.dist_coeffs_std is None and found.covariance is None


def assert_pose(found: Pose, real: Pose) -> None:
    np.testing.assert_allclose(found.R, real.R, rtol=0, atol=EXACT)
    np.testing.assert_allclose(found.t, real.t, rtol=0, atol=EXACT)  # mm


def assert_imported(calibration, path, fmt: str) -> None:
    for section in calibration.sections():
        made = section.provenance
        assert made.imported_from.format == fmt
        assert made.imported_from.file == path.resolve()
        assert not made.simulated and made.image_set is None and made.inputs == ()


def assert_rig_of_the_twin(calibration) -> None:
    """The rig in aux1 and the main camera's registration, the twin's to 1e-9 mm, with
    no uncertainty."""
    rig = calibration.rig
    assert rig.reference == "aux1" and sorted(rig.cameras) == ["aux2", "aux3", "aux4"]
    for name, placed in rig.cameras.items():
        assert_pose(placed.pose, true_in(name, "aux1"))
        assert placed.covariance is None
    assert calibration.registration.reference == "aux1"
    assert_pose(calibration.registration.main.pose, true_in("main", "aux1"))
    assert calibration.registration.main.covariance is None


# --- writers: each format by its own tool ----------------------------------------------------

def write_opencv(path, name: str = "main", column: bool = True) -> None:
    """As OpenCV's calibration sample writes a camera (distortion N x 1 or 1 x N)."""
    m = model(name)
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    fs.write("calibration_time", "Sun Dec 13 20:00:00 2026")
    fs.write("image_width", m.image_size[0])
    fs.write("image_height", m.image_size[1])
    fs.write("camera_matrix", m.camera_matrix)
    fs.write("distortion_coefficients", m.dist_coeffs.reshape((-1, 1) if column else (1, -1)))
    fs.write("avg_reprojection_error", 0.21)
    fs.release()


def write_opencv_rig(path, reference: str = "aux2") -> None:
    """Every camera, each placed as cv2.stereoCalibrate gives R, T: x_NAME = R x_ref + T."""
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
    fs.write("reference", reference)
    for name in NAMES:
        m = model(name)
        ref_in_camera = true_in(reference, name)
        fs.write(f"{name}_camera_matrix", m.camera_matrix)
        fs.write(f"{name}_distortion_coefficients", m.dist_coeffs.reshape(1, -1))
        fs.write(f"{name}_image_size", np.array(m.image_size, float).reshape(1, 2))
        fs.write(f"{name}_R", ref_in_camera.R)
        fs.write(f"{name}_T", ref_in_camera.t.reshape(3, 1))
    fs.release()


def ros_document(name: str, camera_name: str | None = None) -> dict:
    m = model(name)
    k = m.camera_matrix
    document = {"image_width": m.image_size[0], "image_height": m.image_size[1],
                "camera_matrix": {"rows": 3, "cols": 3, "data": k.ravel().tolist()},
                "distortion_model": "plumb_bob",
                "distortion_coefficients": {"rows": 1, "cols": 5,
                                            "data": m.dist_coeffs.tolist()},
                "rectification_matrix": {"rows": 3, "cols": 3,
                                         "data": np.eye(3).ravel().tolist()},
                "projection_matrix": {"rows": 3, "cols": 4, "data": np.hstack(
                    [k, np.zeros((3, 1))]).ravel().tolist()}}
    if camera_name is not None:
        document["camera_name"] = camera_name
    return document


def kalibr_document(names=NAMES, topics: bool = True) -> dict:
    """A camchain: cam0 the main camera, T_cn_cnm1 in metres."""
    document = {}
    for n, name in enumerate(names):
        m = model(name)
        k = m.camera_matrix
        entry = {"camera_model": "pinhole",
                 "intrinsics": [float(k[0, 0]), float(k[1, 1]), float(k[0, 2]),
                                float(k[1, 2])],
                 "distortion_model": "radtan",
                 "distortion_coeffs": m.dist_coeffs[:4].tolist(),
                 "resolution": list(m.image_size)}
        if topics:
            entry["rostopic"] = f"/{name}/image_raw"
        if n:
            step = true_in(names[n - 1], name)  # x_n = T x_(n-1)
            matrix = np.eye(4)
            matrix[:3, :3], matrix[:3, 3] = step.R, step.t / 1000.0
            entry["T_cn_cnm1"] = matrix.tolist()
        document[f"cam{n}"] = entry
    return document


def write_yaml(path, document: dict) -> None:
    path.write_text(yaml.safe_dump(document, sort_keys=False))


# --- each format read back ------------------------------------------------------------------

@pytest.mark.parametrize("suffix", ["yaml", "xml", "json"])
@pytest.mark.parametrize("column", [True, False])
def test_opencv_camera_read_back_exactly(tmp_path, suffix, column):
    path = tmp_path / f"camera.{suffix}"
    write_opencv(path, "aux3", column)
    assert recognise(path) == "opencv"
    with pytest.raises(InputError, match="names no camera"):
        read_given_calibration(path)
    calibration = read_given_calibration(path, "aux3")
    assert list(calibration.cameras) == ["aux3"]
    assert_camera(calibration.cameras["aux3"], "aux3")
    assert_imported(calibration, path, "opencv")
    assert calibration.rig is None and calibration.registration is None


@pytest.mark.parametrize("reference", ["aux2", "main", "aux1"])
def test_opencv_rig_read_back_in_aux1(tmp_path, reference):
    path = tmp_path / "rig.yaml"
    write_opencv_rig(path, reference)
    assert recognise(path) == "opencv-rig"
    calibration = read_given_calibration(path)
    assert sorted(calibration.cameras) == sorted(NAMES)
    for name in NAMES:
        assert_camera(calibration.cameras[name], name)
    assert_rig_of_the_twin(calibration)
    assert_imported(calibration, path, "opencv-rig")


def test_ros_camera_info_read_back_exactly(tmp_path):
    path = tmp_path / "aux2.yaml"
    write_yaml(path, ros_document("aux2", "aux2"))
    assert recognise(path) == "ros"
    calibration = read_given_calibration(path)
    assert list(calibration.cameras) == ["aux2"]
    assert_camera(calibration.cameras["aux2"], "aux2")
    assert_imported(calibration, path, "ros")


def test_ros_rational_polynomial(tmp_path):
    document = ros_document("main", "main")
    eight = [-0.05, 0.28, -0.0015, 0.0016, 0.01, 0.002, -0.003, 0.004]
    document.update(distortion_model="rational_polynomial",
                    distortion_coefficients={"rows": 1, "cols": 8, "data": eight})
    path = tmp_path / "main.yaml"
    write_yaml(path, document)
    found = read_given_calibration(path).cameras["main"].model
    np.testing.assert_allclose(found.dist_coeffs, eight, rtol=0, atol=EXACT)


def test_kalibr_camchain_read_back_in_mm(tmp_path):
    path = tmp_path / "camchain.yaml"
    write_yaml(path, kalibr_document())
    assert recognise(path) == "kalibr"
    calibration = read_given_calibration(path)
    assert list(calibration.cameras) == list(NAMES)
    for name in NAMES:
        assert_camera(calibration.cameras[name], name, 4)
    assert_rig_of_the_twin(calibration)
    assert_imported(calibration, path, "kalibr")


def test_kalibr_cameras_without_a_topic_are_named_by_their_place(tmp_path):
    path = tmp_path / "camchain.yaml"
    write_yaml(path, kalibr_document(("main", "aux1"), topics=False))
    calibration = read_given_calibration(path)
    assert list(calibration.cameras) == ["cam0", "cam1"]
    assert calibration.registration is None and calibration.rig.reference == "cam0"
    assert_pose(calibration.rig.cameras["cam1"].pose, true_in("aux1", "main"))


def test_an_imported_calibration_is_written_and_shown_without_sigma(tmp_path):
    """Written into calibration.yaml it says where it came from and has no one-sigma;
    read again it is the same; the summaries, the report and the chain show it."""
    from core.pipeline.registry import step_named
    from core.reporting.chain import DONE, calibration_chain
    from core.reporting.report import calibration_report
    from core.reporting.text import summary_lines

    source = tmp_path / "camchain.yaml"
    write_yaml(source, kalibr_document())
    imported = read_given_calibration(source)
    out = tmp_path / "calibration.yaml"
    save_calibration(out, imported)
    document = yaml.safe_load(out.read_text())
    for entry in document["cameras"].values():
        assert entry["provenance"]["imported_from"] == {
            "file": "camchain.yaml", "format": "kalibr",
            "sha256": imported.cameras["main"].provenance.imported_from.sha256}
        assert not any("std" in key or key == "covariance" for key in entry)
        assert set(entry.get("pose_in_reference", {"R": 0, "t": 0})) == {"R", "t"}
    assert set(document["main_in_reference"]) == {"R", "t", "provenance", "state"}
    again = load_calibration(out)
    assert_rig_of_the_twin(again)
    assert_imported(again, source, "kalibr")
    assert [s.provenance.id for s in again.sections()] == [
        s.provenance.id for s in read_given_calibration(source).sections()]
    lines = [line for step in ("intrinsics", "rig")
             for summary in step_named(step).summarize(again, None)
             for line in summary_lines(summary)]
    assert any("aux2 at t" in line for line in lines)
    assert not any("one-sigma" in line for line in lines)
    page = calibration_report(again, str(out))
    assert "imported from a Kalibr camchain" in page and "camchain.yaml" in page
    assert all(step.state == DONE for step in calibration_chain(again, list(NAMES))
               if step.key in ("intrinsics", "rig", "registration"))


# --- with an image set ----------------------------------------------------------------------

def tiny_set(folder, cameras=("main", "aux1"), size_of=None, entries=None):
    """An image set of one blank image a camera (of the twin's size, or `size_of`'s)."""
    (folder / "img").mkdir(parents=True)
    frames = []
    for name in cameras:
        width, height = (size_of or {}).get(name, model(name).image_size)
        cv2.imwrite(str(folder / "img" / f"{name}.png"), np.zeros((height, width), np.uint8))
        frames.append({"image": f"img/{name}.png", "camera": name, "target": "board",
                       "role": "rig", "shot": 0})
    return write_manifest(folder, {"board": BOARD}, frames,
                          {name: (entries or {}).get(name, {}) for name in cameras})


def test_a_file_naming_no_camera_goes_to_the_camera_the_set_says(tmp_path):
    folder = tmp_path / "set"
    (folder).mkdir()
    write_opencv(folder / "aux1.xml", "aux1")
    write_yaml(folder / "main.yaml", ros_document("main"))
    manifest = tiny_set(folder, entries={"aux1": {"intrinsics": "aux1.xml"},
                                         "main": {"intrinsics": "main.yaml"}})
    supplied = supplied_calibration(load_imageset(manifest), None)
    assert sorted(supplied.cameras) == ["aux1", "main"]
    assert_camera(supplied.cameras["aux1"], "aux1")
    assert_camera(supplied.cameras["main"], "main")
    one = tmp_path / "one"
    lone = tiny_set(one, ("aux3",))
    write_opencv(tmp_path / "aux3.json", "aux3")
    assert list(supplied_calibration(load_imageset(lone), tmp_path / "aux3.json").cameras) \
        == ["aux3"]


def test_a_step_runs_on_imported_intrinsics_from_the_command_line(rendered, shared_detections,
                                                                  tmp_path, capsys):
    """`rotvis rig SET --calib camchain.yaml`: the rig and the registration computed on
    Kalibr's (true) intrinsics, near the truth; the intrinsics written as imported, and
    the results computed from them."""
    folder = rendered("axes", 5)
    source = tmp_path / "camchain.yaml"
    write_yaml(source, kalibr_document())
    out = tmp_path / "calibration.yaml"
    assert main(["rig", str(folder), "-o", str(out), "--calib", str(source), "--sequential",
                 "-q"]) == 0
    capsys.readouterr()
    written = load_calibration(out)
    imported = {c.provenance.id for c in written.cameras.values()}
    assert all(c.provenance.imported_from.format == "kalibr"
               for c in written.cameras.values())
    rig, registration = written.rig, written.registration
    assert rig.provenance.imported_from is None and rig.provenance.by == "rotvis rig"
    assert set(rig.provenance.inputs) <= imported and rig.provenance.inputs
    for name, placed in rig.cameras.items():
        real = true_in(name, "aux1")
        assert np.linalg.norm(placed.pose.t - real.t) < 5 * placed.translation_std_mm + 0.05
    real = true_in("main", "aux1")
    assert np.linalg.norm(registration.main.pose.t - real.t) < \
        5 * registration.main.translation_std_mm + 0.05


def test_the_axes_are_measured_in_an_imported_rig(rendered, shared_detections, tmp_path,
                                                   capsys):
    """`rotvis batch SET --steps axes --calib camchain.yaml`: the joint adjustment holds
    Kalibr's rig and intrinsics, which carry no uncertainty, as given; the axes come out
    at the truth, computed from the imported sections."""
    from core.procedures.axes import direction_error_deg, position_error_mm

    folder = rendered("axes", 5)
    source = tmp_path / "camchain.yaml"
    write_yaml(source, kalibr_document())
    out = tmp_path / "calibration.yaml"
    assert main(["batch", str(folder), "-o", str(out), "--steps", "axes", "--calib",
                 str(source), "-q"]) == 0
    capsys.readouterr()
    written = load_calibration(out)
    assert {written.rig.provenance.id, written.registration.provenance.id} <= set(
        written.turntable.provenance.inputs)
    truth = load_calibration(folder / "truth.yaml").turntable.axes
    for name in ("pan", "tilt"):
        found, real = getattr(written.turntable.axes, name), getattr(truth, name)
        assert direction_error_deg(found.axis, real.axis) < 5 * found.direction_std_deg
        assert position_error_mm(found.axis, real.axis) < 5 * found.point_std_mm + 0.01


def test_align_takes_the_intrinsics_of_an_opencv_file_and_leaves_it_as_it_is(tmp_path,
                                                                              capsys):
    source = tmp_path / "main.xml"
    write_opencv(source, "main")
    before = source.read_bytes()
    sequence = tmp_path / "rig.yaml"
    write_yaml(sequence, {
        "rotvis_sequence": 1, "settle_s": 0.0,
        "turntable": {"driver": "sim", "axes": {"pan": "pan", "tilt": "tilt"}},
        "targets": {"wall": BOARD},
        "cameras": {"main": {"backend": "twin", "target": "wall"}},
        "alignment": {"stage": {"driver": "sim-stage", "axes": {"x": "x", "z": "z"}},
                      "camera": "main", "target": "wall",
                      "pan_deg": {"from": -10, "to": 10, "step": 4}, "tolerance_mm": 0.5,
                      "max_steps": 3}})
    assert main(["align", str(sequence), "--calib", str(source), "-q"]) == 0
    out = capsys.readouterr().out
    assert "aligned: " in out and "marked stale" not in out
    assert source.read_bytes() == before


# --- refusals, each one line ---------------------------------------------------------------

def _refused(args, capsys) -> str:
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("rotvis: error: ")
    return err


def test_intrinsics_of_another_image_size_are_refused(tmp_path, capsys):
    manifest = tiny_set(tmp_path / "set", size_of={"aux1": (640, 512)})
    source = tmp_path / "aux1.yaml"
    write_yaml(source, ros_document("aux1", "aux1"))
    out = tmp_path / "calibration.yaml"
    err = _refused(["rig", str(manifest), "-o", str(out), "--calib", str(source), "-q"],
                   capsys)
    assert str(source) in err and "camera aux1" in err
    assert "1280 × 1024" in err and "640 × 512" in err
    assert not out.exists()


def test_a_camera_the_set_lacks_is_refused(tmp_path, capsys):
    manifest = tiny_set(tmp_path / "set")
    source = tmp_path / "camchain.yaml"
    write_yaml(source, kalibr_document(("main", "aux1", "aux2")))
    err = _refused(["rig", str(manifest), "-o", str(tmp_path / "c.yaml"), "--calib",
                    str(source), "-q"], capsys)
    assert str(source) in err and "camera aux2" in err and "main, aux1" in err


def test_a_kalibr_model_rotvis_has_not_is_refused(tmp_path, capsys):
    manifest = tiny_set(tmp_path / "set")
    document = kalibr_document(("main", "aux1"))
    document["cam1"]["distortion_model"] = "equidistant"
    source = tmp_path / "camchain.yaml"
    write_yaml(source, document)
    err = _refused(["rig", str(manifest), "-o", str(tmp_path / "c.yaml"), "--calib",
                    str(source), "-q"], capsys)
    assert f"{source}: cam1" in err and "equidistant" in err and "radtan" in err


@pytest.mark.parametrize("content", [
    "just: [a, mapping]\n", "%YAML:1.0\n---\nsomething_else: 3\n",
    "<?xml version=\"1.0\"?>\n<opencv_storage><x>1</x></opencv_storage>\n"])
def test_a_file_of_none_of_these_is_refused(tmp_path, capsys, content):
    manifest = tiny_set(tmp_path / "set")
    source = tmp_path / "other.yaml"
    source.write_text(content)
    err = _refused(["rig", str(manifest), "-o", str(tmp_path / "c.yaml"), "--calib",
                    str(source), "-q"], capsys)
    assert f"{source}: not a calibration that rotvis reads" in err and "Kalibr" in err


def test_a_file_that_is_not_valid_yaml_is_refused_with_its_line(tmp_path, capsys):
    manifest = tiny_set(tmp_path / "set")
    source = tmp_path / "other.yaml"
    source.write_text("cameras:\n  main: [\n")
    err = _refused(["rig", str(manifest), "-o", str(tmp_path / "c.yaml"), "--calib",
                    str(source), "-q"], capsys)
    assert f"{source}:3: not valid YAML" in err


def test_a_filestorage_that_does_not_parse_is_refused_with_its_line(tmp_path, capsys):
    manifest = tiny_set(tmp_path / "set")
    source = tmp_path / "broken.yaml"
    source.write_text("%YAML:1.0\n---\nimage_width: 1224\ncamera_matrix: [3\n")
    err = _refused(["rig", str(manifest), "-o", str(tmp_path / "c.yaml"), "--calib",
                    str(source), "-q"], capsys)
    assert f"{source}:4: OpenCV cannot read it as a FileStorage" in err


# --- the desktop application ----------------------------------------------------------------

def test_the_intrinsics_wizard_imports_a_file_into_the_project(window, tmp_path):
    wizard = window.open_intrinsics()
    page = wizard.page(0)
    source = tmp_path / "camchain.yaml"
    write_yaml(source, kalibr_document())
    page.import_file(str(source))
    written = load_calibration(window.project / "calibration.yaml")
    assert sorted(written.cameras) == sorted(NAMES)
    assert_rig_of_the_twin(written)
    assert_imported(written, source, "kalibr")
    assert "calibration.yaml" in page.status.text()
    shown = window.results.toPlainText()  # the window shows what was imported, without σ
    assert "aux2 at t" in shown and "one-sigma" not in shown

    bad = tmp_path / "wrong.yaml"
    document = ros_document("aux1", "aux1")
    document["image_width"] = 640
    write_yaml(bad, document)
    before = (window.project / "calibration.yaml").read_text()
    page.import_file(str(bad))
    said = page.status.text()
    assert said.startswith("Not imported: ") and str(bad) in said and "\n" not in said
    assert "640 × 1024" in said and "1280 × 1024" in said
    assert (window.project / "calibration.yaml").read_text() == before
