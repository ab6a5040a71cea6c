"""The calibration model: typed sections read and written whole, schema 1 migrated, the
provenance and validity of every section, and the one writer (a lock, foreign files left
as they were, image sets never reused)."""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest
import yaml

from core.calibration.cameras import CameraIntrinsics
from core.calibration.document import (
    Calibration,
    calibration_document,
    calibration_from_document,
    load_calibration,
    save_calibration,
)
from core.calibration.provenance import ImageSetRef, Provenance
from core.errors import InputError, SchemaError
from core.files import plain
from core.geometry.camera import CameraModel
from core.project import CalibrationFile, Project

CAMERA = {"image_size": [1280, 1024],
          "camera_matrix": [[1700.5, 0, 641.2], [0, 1701.5, 511.9], [0, 0, 1]],
          "dist_coeffs": [-0.21, 0.13, 0.001, -0.0005, 0.02], "rms_px": 0.05}
POSE = {"R": np.eye(3).tolist(), "t": [1.0, 2.0, 3.0]}
AXIS = {"direction": [0.0, -1.0, 0.0], "point": [-26.5, 0.0, -77.6]}
OFFSET = {"distance_mm": 82.0, "azimuth_deg": 18.9, "move_camera_mm": [-26.5, 0.0, -77.6],
          "move_world_mm": {"dY": 26.6, "dZ": 77.6}, "axis_in_camera": AXIS}
SCHEMA_1 = {  # a calibration as rotvis wrote it before provenance
    "rotvis_calibration": 1, "created": "2026-12-01T09:00:00Z", "software": "rotvis 0.1.0",
    "cameras": {"main": CAMERA, "aux1": CAMERA,
                "aux2": {**CAMERA, "pose_in_reference": POSE}},
    "rig_reference": "aux1", "rig": {"rms_px": 0.02, "shots": 9},
    "main_in_reference": {**POSE, "rotation_std_deg": 0.01, "translation_std_mm": 0.1,
                          "shots": 12},
    "turntable": {"frame": "main", "pan": AXIS, "tilt": {"direction": [1.0, 0, 0],
                                                         "point": [0, 25.0, -75.0]},
                  "reading_noise_deg": 0.003, "made_with": "a newer rotvis"},
    "offset": OFFSET,
    "localization": {"frame": "main", "positions": {"P01": {
        "xyz": [37.4, 155.8, 653.3], "covariance_mm2": (np.eye(3) * 0.01).tolist()}}},
    "notes": {"lens": "12 mm"}}


def _schema_1(**changes) -> Calibration:
    return calibration_from_document({**SCHEMA_1, **changes}, "test", None)


def test_schema_1_is_migrated_with_stable_identities_and_inferred_inputs():
    first, again = _schema_1(), _schema_1()
    assert [s.address for s in first.sections()] == [
        "cameras.main", "cameras.aux1", "cameras.aux2", "rig", "registration", "turntable",
        "offset", "localization"]
    assert [s.provenance.id for s in first.sections()] == [
        s.provenance.id for s in again.sections()]  # read twice: the same identities
    ids = {s.address: s.provenance.id for s in first.sections()}
    assert set(first.registration.provenance.inputs) == {ids["cameras.main"],
                                                         ids["cameras.aux1"], ids["rig"]}
    assert ids["registration"] in first.turntable.provenance.inputs
    assert first.localization.provenance.inputs == (ids["cameras.main"], ids["turntable"])
    assert all(not s.provenance.simulated and not s.is_stale for s in first.sections())
    assert first.turntable.provenance.created == "2026-12-01T09:00:00Z"
    simulated = _schema_1(simulated={"scenario": "full", "seed": 1})
    assert all(s.provenance.simulated for s in simulated.sections())  # moved into each


def test_a_round_trip_keeps_every_section_and_every_key_of_other_writers(tmp_path):
    path = tmp_path / "calibration.yaml"
    written = _schema_1()
    save_calibration(path, written)
    text = path.read_text()
    plainly = yaml.load(text, Loader=yaml.BaseLoader)  # any YAML library reads it
    assert plainly["rotvis_calibration"] == "2" and plainly["cameras"]["main"]["state"] == "valid"
    read = load_calibration(path)
    assert read.file_created.endswith("Z") and read.file_software.startswith("rotvis ")
    now = {"created": plainly["created"]}  # a document is created when it is written
    assert plain(calibration_document(read, tmp_path)) | now == plain(
        calibration_document(written, tmp_path)) | now
    assert read.turntable.extra == {"made_with": "a newer rotvis"}
    assert read.extra == {"notes": {"lens": "12 mm"}}
    assert read.rig.cameras["aux2"].pose.t.tolist() == [1.0, 2.0, 3.0]


def test_new_intrinsics_make_what_was_computed_through_them_stale():
    calibration = _schema_1()
    old = calibration.cameras["main"]
    new = CameraIntrinsics(name="main", model=old.model, rms_px=0.04,
                           provenance=Provenance.new("a test", simulated=False))
    after = calibration.with_results([new], since="2026-12-20T10:00:00Z")
    stale = {s.address: s.validity for s in after.sections() if s.is_stale}
    assert set(stale) == {"registration", "turntable", "offset", "localization"}
    assert stale["offset"].stale_because == ("it was computed from the intrinsics of camera "
                                             "main (computed again on 2026-12-20T10:00:00Z)")
    assert stale["turntable"].stale_since == "2026-12-20T10:00:00Z"
    assert "the main camera's registration (stale:" in stale["turntable"].stale_because
    assert after.cameras["main"] is new and not after.rig.is_stale
    # the same section again (the same identity) changes nothing
    assert not any(s.is_stale for s in calibration.with_results([old]).sections())


def test_a_move_of_the_main_camera_makes_what_depends_on_its_place_stale():
    moved = _schema_1().after_camera_moved("main", "the main camera was moved by the "
                                                   "alignment of 2026-12-20T10:12:00Z")
    stale = {s.address for s in moved.sections() if s.is_stale}
    assert stale == {"registration", "turntable", "offset", "localization"}
    assert moved.turntable.validity.stale_because.startswith("the main camera was moved")
    # axes written in aux1 do not depend on where the main camera stands
    in_aux1 = _schema_1(turntable={**SCHEMA_1["turntable"], "frame": "aux1"},
                        main_in_reference=None, localization=None)
    assert not in_aux1.after_camera_moved("main", "moved").turntable.is_stale


@pytest.mark.parametrize("change, words", [
    ({"turntable": {"frame": "main", "pan": {"direction": [0, 1], "point": [0, 0, 0]}}},
     "test.turntable.pan: 'direction' must be 3 numbers"),
    ({"offset": {**OFFSET, "distance_mm": "far"}},
     "test.offset: 'distance_mm' must be a finite number"),
    ({"cameras": {"main": {**CAMERA, "dist_coeffs": [1, 2, 3]}}},
     "dist_coeffs must have 4, 5, 8, 12 or 14 numbers"),
    ({"localization": {"frame": "main", "positions": {"P01": {"xyz": [".nan", 0, 0]}}}},
     "'xyz' must be 3"),
])
def test_a_wrong_value_is_said_with_its_place(change, words):
    with pytest.raises(SchemaError, match=words.replace("(", r"\(").replace(".", r"\.")):
        _schema_1(**change)


def test_provenance_names_the_image_set_relative_to_the_file(tmp_path):
    folder = tmp_path / "project"
    (folder / "sets" / "intrinsics-001").mkdir(parents=True)
    manifest = folder / "sets" / "intrinsics-001" / "imageset.yaml"
    made = Provenance.new("rotvis intrinsics", simulated=True,
                          image_set=ImageSetRef(manifest, "ab" * 32))
    camera = CameraIntrinsics(name="main", model=_schema_1().cameras["main"].model,
                              provenance=made)
    path = folder / "calibration.yaml"
    save_calibration(path, Calibration().with_results([camera]))
    entry = yaml.safe_load(path.read_text())["cameras"]["main"]["provenance"]
    assert entry["image_set"] == "sets/intrinsics-001/imageset.yaml"
    assert entry["image_set_sha256"] == "ab" * 32 and entry["simulated"] is True
    assert load_calibration(path).cameras["main"].provenance.image_set.manifest == manifest


def _commit_many(path: str, name: str) -> None:
    """A writer in another process: 20 commits of camera `name`, each read-merge-write."""
    model = CameraModel(np.array(CAMERA["camera_matrix"], float), np.zeros(5), (1280, 1024))
    for k in range(20):
        CalibrationFile(path).commit([CameraIntrinsics(
            name=name, model=model, rms_px=float(k),
            provenance=Provenance.new(f"writer {name}", simulated=False))])


def test_two_writers_at_once_lose_nothing(tmp_path):
    path = str(tmp_path / "calibration.yaml")
    context = multiprocessing.get_context("spawn")
    writers = [context.Process(target=_commit_many, args=(path, name))
               for name in ("main", "aux1")]
    for writer in writers:
        writer.start()
    for writer in writers:
        writer.join(120)
        assert writer.exitcode == 0
    cameras = load_calibration(path).cameras
    assert set(cameras) == {"main", "aux1"}
    assert cameras["main"].rms_px == cameras["aux1"].rms_px == 19.0


@pytest.mark.parametrize("foreign", [
    "cameras: [oops\n",  # broken YAML
    "%YAML:1.0\n---\nimage_width: 1224\ncamera_matrix: !!opencv-matrix\n  rows: 3\n",
    "image_width: 640\ncamera_name: left\n",  # a ROS camera_info saved under that name
])
def test_a_foreign_file_is_left_as_it_is_and_the_results_go_beside_it(tmp_path, foreign):
    path = tmp_path / "calibration.yaml"
    path.write_text(foreign)
    before = path.read_bytes()
    camera = _schema_1().cameras["main"]
    written = CalibrationFile(path).commit([camera])
    assert path.read_bytes() == before
    assert written.path == tmp_path / "calibration-1.yaml" and written.path.name in written.note
    assert "calibration.yaml is not a rotvis calibration file" in written.note
    assert load_calibration(written.path).cameras["main"].provenance.id == camera.provenance.id
    again = CalibrationFile(path).commit([camera])  # into the same file, said once
    assert again.path == written.path and again.note is None and path.read_bytes() == before
    assert not (tmp_path / "calibration-2.yaml").exists()
    assert CalibrationFile(path).in_use().path == written.path
    assert CalibrationFile(path).record_camera_moved("main", "moved").path == written.path
    assert path.read_bytes() == before


def test_beside_a_foreign_file_another_program_s_file_is_not_written_either(tmp_path):
    path, taken = tmp_path / "calibration.yaml", tmp_path / "calibration-1.yaml"
    path.write_text("image_width: 640\ncamera_name: left\n")
    taken.write_text("cameras: [oops\n")
    written = CalibrationFile(path).commit([_schema_1().cameras["main"]])
    assert written.path == tmp_path / "calibration-2.yaml"
    assert taken.read_text() == "cameras: [oops\n"


def test_the_project_never_reuses_a_set_folder(tmp_path):
    project = Project(tmp_path)
    first, second = project.new_set("offset"), project.new_set("offset")
    assert (first.name, second.name) == ("offset-001", "offset-002")
    (tmp_path / "sets" / "offset-007").mkdir()
    assert project.new_set("offset").name == "offset-008"
    assert project.resumable_set("offset", lambda folder: False).name == "offset-009"
    unfinished = project.resumable_set("offset", lambda folder: True)
    assert unfinished.name == "offset-009"  # stopped part way, named by no result
    manifest = unfinished / "imageset.yaml"
    manifest.write_text("rotvis_imageset: 1\n")
    project.commit([CameraIntrinsics(
        name="main", model=_schema_1().cameras["main"].model,
        provenance=Provenance.new("t", simulated=False,
                                  image_set=ImageSetRef(manifest, "0" * 64)))])
    assert project.resumable_set("offset", lambda folder: True).name == "offset-010"
    assert sorted(p.name for p in (tmp_path / "sets").iterdir())[-1] == "offset-010"


def test_moving_a_camera_of_an_empty_or_missing_file_is_refused(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        CalibrationFile(tmp_path / "calibration.yaml").record_camera_moved("main", "moved")
    assert not (tmp_path / "calibration.yaml").exists()
    empty = tmp_path / "empty.yaml"
    empty.write_text("rotvis_calibration: 2\n")
    with pytest.raises(InputError, match="holds no results to mark"):
        CalibrationFile(empty).record_camera_moved("main", "moved")
    assert empty.read_text() == "rotvis_calibration: 2\n"


def test_the_older_names_of_three_spreads_still_load_and_the_new_ones_are_written():
    """`std_mm` alone is the one-sigma of a distance; files before that rule wrote the
    closed form's spread, the check's per-axis spread and a position's whole one-sigma
    under it."""
    from core.calibration.fields import Fields
    from core.calibration.localization import LocatedPosition
    from core.calibration.offset import ClosedForm, OffsetCheck

    old = Fields({"mean_mm": 71.6, "median_mm": 71.5, "std_mm": 1.9, "pairs": 10,
                  "frames": ["a.png", "b.png"], "theta_deg": 20.0, "model_residual_px": 0.46,
                  "assumption_holds": False}, "offset.closed_form")
    closed = ClosedForm.from_fields(old)
    assert closed.spread_mm == 1.9 and old.rest() == {}
    assert closed.to_document()["spread_mm"] == 1.9 and "std_mm" not in closed.to_document()
    old = Fields({"frames": 13, "std_mm": [0.449, 0.271, 0.031]}, "offset.verification")
    check = OffsetCheck.from_fields(old)
    assert list(check.xyz_std_mm) == [0.449, 0.271, 0.031] and old.rest() == {}
    assert "xyz_std_mm" in check.to_document() and "std_mm" not in check.to_document()
    new = Fields({"frames": 13, "xyz_std_mm": [0.4, 0.3, 0.03], "std_mm": [9, 9, 9]}, "o.v")
    assert list(OffsetCheck.from_fields(new).xyz_std_mm) == [0.4, 0.3, 0.03]
    old = Fields({"xyz": [1, 2, 3], "std_mm": 0.2, "covariance_mm2": np.eye(3).tolist()},
                 "localization.positions.P01")
    position = LocatedPosition.from_fields(old)
    assert old.rest() == {} and position.radial_std_mm == pytest.approx(np.sqrt(3))
    written = position.to_document()
    assert written["radial_std_mm"] == pytest.approx(np.sqrt(3)) and "std_mm" not in written


def test_what_a_change_would_make_stale_is_told_without_writing(tmp_path):
    path = tmp_path / "calibration.yaml"
    save_calibration(path, _schema_1())
    before = path.read_bytes()
    calibration_file = CalibrationFile(path)
    new = CameraIntrinsics(name="main", model=_schema_1().cameras["main"].model,
                           provenance=Provenance.new("intrinsics", simulated=False))
    told = calibration_file.staled_by_commit([new])
    moved = calibration_file.staled_by_camera_moved("main", "moved")
    assert path.read_bytes() == before  # told, nothing written
    labels = ["the main camera's registration", "the turntable's axes",
              "the optical centre's offset from the pan axis", "the localized positions"]
    assert told == moved == labels
    assert calibration_file.staled_by_commit([_schema_1().cameras["main"]]) == []  # the same
    marked = calibration_file.record_camera_moved("main", "moved").calibration
    assert [s.label for s in marked.sections() if s.is_stale] == labels
    assert calibration_file.staled_by_camera_moved("main", "moved") == []  # stale already
    assert CalibrationFile(tmp_path / "none.yaml").staled_by_camera_moved("main", "x") == []
