"""The whole rig in other tools' formats (`rotvis export --format urdf|tf|kalibr|opencv-rig`,
`--format ros --camera all`), on the twin's true calibration, each read back with the
other tool's own reader: a URDF parser's forward kinematics against rotvis's chain,
Kalibr's chain composed back, OpenCV's FileStorage and stereoRectify, PyYAML."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import cv2
import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation

from app.cli.main import main
from core.calibration.document import Calibration, save_calibration
from core.calibration.turntable import AxesInFrame, AxisEstimate
from core.errors import InputError
from core.formats.export import FORMATS, export
from core.geometry.kinematics import (
    Pose,
    miss_distance_mm,
    rotation_about,
    skew_angle_deg,
    unit,
)
from core.pipeline.context import StepInputs
from core.pipeline.localize import calibrated_turntable
from core.twin.projected import projected_set

AUX = ("aux1", "aux2", "aux3", "aux4")


@pytest.fixture(scope="module")
def truth() -> Calibration:
    """The twin's true calibration of the whole rig (main and four auxiliary cameras,
    the registration, both axes in frame main)."""
    return projected_set("full", 0).truth


def with_tilt(calibration: Calibration, tilt) -> Calibration:
    table = calibration.turntable
    return replace(calibration, turntable=replace(
        table, axes=replace(table.axes, tilt=None if tilt is None else AxisEstimate(tilt))))


@pytest.fixture(scope="module")
def skewed(truth) -> Calibration:
    """The truth with its tilt axis turned 2° further from perpendicular to pan and moved
    5 mm further from it: skew and miss larger than the twin's."""
    tilt, pan = truth.turntable.axes.tilt.axis, truth.turntable.axes.pan.axis
    aside = unit(np.cross(tilt.direction, pan.direction))
    turned = rotation_about(aside, math.radians(-2.0)) @ tilt.direction
    return with_tilt(truth, replace(tilt, direction=turned, point_mm=tilt.point_mm - 5 * aside))


def reference_chain(calibration: Calibration):
    """rotvis's own chain: the main camera's pose in main at readings, as localization
    takes the axes from the calibration."""
    return calibrated_turntable(StepInputs(calibration, "localize", False))


def expected_in_main(calibration: Calibration) -> dict[str, Pose]:
    """Every camera in main at pan = tilt = 0, from the rig and the registration."""
    reference_in_main = calibration.registration.main.pose.inverse()
    out = {"main": Pose.identity(), "aux1": reference_in_main}
    for name, placed in calibration.rig.cameras.items():
        out[name] = placed.pose.then(reference_in_main)
    return out


def same_pose(matrix_m: np.ndarray, pose: Pose) -> None:
    """A 4 x 4 matrix (metres) is `pose` (mm): translation to 1e-9 mm, rotation to 1e-12."""
    assert np.abs(matrix_m[:3, 3] * 1000.0 - pose.t).max() < 1e-9
    assert np.abs(matrix_m[:3, :3] - pose.R).max() < 1e-12


def load_urdf(path):
    import yourdfpy

    return yourdfpy.URDF.load(str(path), load_meshes=False, build_collision_scene_graph=False)


# --- URDF ------------------------------------------------------------------------------------

@pytest.mark.parametrize("rig", ["truth", "skewed"])
def test_urdf_forward_kinematics_is_rotvis_chain(rig, request, tmp_path):
    calibration = request.getfixturevalue(rig)
    pan, tilt = calibration.turntable.axes.pan.axis, calibration.turntable.axes.tilt.axis
    assert skew_angle_deg(pan, tilt) > 0.15 and miss_distance_mm(pan, tilt) > 2.0
    path = tmp_path / "rig.urdf"
    export(calibration, "urdf", path)
    robot = load_urdf(path)
    assert robot.actuated_joint_names == ["pan", "tilt"]
    chain = reference_chain(calibration)
    rng = np.random.default_rng(18)
    for pan_deg, tilt_deg in rng.uniform(-180.0, 180.0, (20, 2)):
        robot.update_cfg({"pan": math.radians(pan_deg), "tilt": math.radians(tilt_deg)})
        same_pose(robot.get_transform("main", "base"), chain.motion(pan_deg, tilt_deg))
    robot.update_cfg({"pan": 0.0, "tilt": 0.0})
    for name, pose in expected_in_main(calibration).items():  # main: base itself
        same_pose(robot.get_transform(name, "base"), pose)


def test_urdf_axes_and_joint_points(skewed, tmp_path):
    """The joints stand on the axes and point along them; the tilt joint is carried by
    the pan stage, at the miss from the pan joint."""
    path = tmp_path / "rig.urdf"
    export(skewed, "urdf", path)
    joints = load_urdf(path).joint_map
    pan, tilt = skewed.turntable.axes.pan.axis, skewed.turntable.axes.tilt.axis
    assert np.abs(joints["pan"].axis - pan.direction).max() < 1e-12
    assert np.abs(joints["tilt"].axis - tilt.direction).max() < 1e-12
    pan_at = joints["pan"].origin[:3, 3] * 1000.0
    tilt_at = pan_at + joints["tilt"].origin[:3, 3] * 1000.0
    assert pan.distance_to(pan_at) < 1e-9 and tilt.distance_to(tilt_at) < 1e-9
    assert joints["tilt"].parent == "pan_stage"
    assert abs(np.linalg.norm(tilt_at - pan_at) - miss_distance_mm(pan, tilt)) < 1e-9


def test_urdf_axes_written_in_aux1_are_carried_into_main(truth, tmp_path):
    table = truth.turntable
    into_aux1 = truth.registration.main.pose
    in_aux1 = AxesInFrame("aux1", AxisEstimate(table.axes.pan.axis.moved(into_aux1)),
                          AxisEstimate(table.axes.tilt.axis.moved(into_aux1)))
    moved = replace(truth, turntable=replace(table, axes=in_aux1))
    export(moved, "urdf", tmp_path / "rig.urdf")
    robot = load_urdf(tmp_path / "rig.urdf")
    chain = reference_chain(truth)
    robot.update_cfg({"pan": math.radians(37.0), "tilt": math.radians(-21.0)})
    same_pose(robot.get_transform("main", "base"), chain.motion(37.0, -21.0))


def test_one_axis_rig_has_pan_only(truth, tmp_path):
    one_axis = with_tilt(truth, None)
    export(one_axis, "urdf", tmp_path / "rig.urdf")
    robot = load_urdf(tmp_path / "rig.urdf")
    assert robot.actuated_joint_names == ["pan"]
    assert "tilt" not in robot.joint_map and "tilt_stage" not in robot.link_map
    chain = reference_chain(one_axis)
    for pan_deg in (-150.0, 12.5, 95.0):
        robot.update_cfg({"pan": math.radians(pan_deg)})
        same_pose(robot.get_transform("main", "base"), chain.motion(pan_deg, 0.0))


def test_urdf_limits(truth, tmp_path):
    """The calibrated readings when the calibration keeps them; else a full turn either
    way, and the file says why."""
    export(truth, "urdf", tmp_path / "unknown.urdf")
    text = (tmp_path / "unknown.urdf").read_text()
    assert "keeps no range of pan readings" in text
    limit = load_urdf(tmp_path / "unknown.urdf").joint_map["pan"].limit
    assert (limit.lower, limit.upper) == (-2 * math.pi, 2 * math.pi)
    ranged = replace(truth, turntable=replace(
        truth.turntable, calibrated_range_deg={"pan": (-90.0, 120.0), "tilt": (-30.0, 45.0)}))
    export(ranged, "urdf", tmp_path / "ranged.urdf")
    joints = load_urdf(tmp_path / "ranged.urdf").joint_map
    assert joints["pan"].limit.lower == pytest.approx(math.radians(-90.0), abs=1e-15)
    assert joints["pan"].limit.upper == pytest.approx(math.radians(120.0), abs=1e-15)
    assert joints["tilt"].limit.lower == pytest.approx(math.radians(-30.0), abs=1e-15)
    assert joints["tilt"].limit.upper == pytest.approx(math.radians(45.0), abs=1e-15)


def test_urdf_needs_axes(truth, tmp_path):
    with pytest.raises(InputError, match="no turntable axes") as raised:
        export(replace(truth, turntable=None), "urdf", tmp_path / "rig.urdf", where="calib.yaml")
    assert raised.value.where == "calib.yaml"
    assert not (tmp_path / "rig.urdf").exists()


# --- Kalibr -----------------------------------------------------------------------------------

def test_kalibr_camchain(truth, tmp_path):
    path = tmp_path / "camchain.yaml"
    export(truth, "kalibr", path)
    chain = yaml.safe_load(path.read_text())
    assert list(chain) == ["cam0", "cam1", "cam2", "cam3", "cam4"]
    names = [entry["rostopic"].split("/")[1] for entry in chain.values()]
    assert names == ["main", *AUX]
    assert all(chain[f"cam{i}"]["rostopic"] == f"/{n}/image_raw" for i, n in enumerate(names))
    assert "T_cn_cnm1" not in chain["cam0"]
    expected = expected_in_main(truth)
    cam_in_cam0 = np.eye(4)
    for index, name in enumerate(names):
        entry, model = chain[f"cam{index}"], truth.cameras[name].model
        k = model.camera_matrix
        assert entry["camera_model"] == "pinhole" and entry["distortion_model"] == "radtan"
        assert np.abs(np.subtract(entry["intrinsics"],
                                  [k[0, 0], k[1, 1], k[0, 2], k[1, 2]])).max() < 1e-9
        assert np.abs(np.subtract(entry["distortion_coeffs"], model.dist_coeffs[:4])).max() \
            < 1e-9
        assert entry["resolution"] == list(model.image_size)
        if index:
            cam_in_cam0 = cam_in_cam0 @ np.linalg.inv(np.array(entry["T_cn_cnm1"]))
        same_pose(cam_in_cam0, expected[name])


@pytest.mark.parametrize("coefficients, named", [
    ([-0.07, 0.12, 0.0004, -0.0003, 0.015], "k3"),
    ([-0.07, 0.12, 0.0004, -0.0003, 0.0, 0.02, 0.0, 0.0], "k4"),
])
def test_kalibr_refuses_what_radtan_cannot_express(truth, tmp_path, coefficients, named):
    aux2 = truth.cameras["aux2"]
    model = replace(aux2.model, dist_coeffs=np.array(coefficients))
    spoiled = replace(truth, cameras={**truth.cameras, "aux2": replace(aux2, model=model)})
    with pytest.raises(InputError) as raised:
        export(spoiled, "kalibr", tmp_path / "camchain.yaml")
    message = str(raised.value)
    assert "aux2" in message and f"no {named} " in message and "\n" not in message
    assert not (tmp_path / "camchain.yaml").exists()


def test_a_camera_the_rig_does_not_place_is_refused(truth, tmp_path):
    with pytest.raises(InputError, match="not registered"):
        export(replace(truth, registration=None), "kalibr", tmp_path / "camchain.yaml")
    rig = replace(truth.rig, cameras={k: v for k, v in truth.rig.cameras.items()
                                      if k != "aux3"})
    with pytest.raises(InputError, match="camera aux3 has no pose in the rig"):
        export(replace(truth, rig=rig), "opencv-rig", tmp_path / "rig.yaml")
    assert list(tmp_path.iterdir()) == []


# --- OpenCV rig -------------------------------------------------------------------------------

@pytest.mark.parametrize("suffix", [".yaml", ".xml", ".json"])
def test_opencv_rig_reads_back(truth, tmp_path, suffix):
    path = tmp_path / f"rig{suffix}"
    export(truth, "opencv-rig", path)
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    assert fs.getNode("reference").string() == "aux1"
    expected = expected_in_main(truth)
    for name in ("main", *AUX):
        model = truth.cameras[name].model
        assert np.abs(fs.getNode(f"{name}_camera_matrix").mat() - model.camera_matrix).max() \
            < 1e-9
        assert np.abs(fs.getNode(f"{name}_distortion_coefficients").mat().ravel()
                      - model.dist_coeffs).max() < 1e-9
        size = fs.getNode(f"{name}_image_size")
        assert [int(size.at(i).real()) for i in range(size.size())] == list(model.image_size)
        # x_NAME = R x_aux1 + T: NAME's pose in aux1, inverted
        in_aux1 = expected[name].then(expected["aux1"].inverse()).inverse()
        assert np.abs(fs.getNode(f"{name}_R").mat() - in_aux1.R).max() < 1e-12
        assert fs.getNode(f"{name}_T").mat().shape == (3, 1)
        assert np.abs(fs.getNode(f"{name}_T").mat().ravel() - in_aux1.t).max() < 1e-9
    fs.release()


def test_opencv_rig_rectifies_a_pair(truth, tmp_path):
    """cv2.stereoRectify takes the file's pair (aux1, aux2) as it stands: a point near
    the turntable, placed in each camera by the rig itself, lands on the same rectified
    row in both."""
    path = tmp_path / "rig.yaml"
    export(truth, "opencv-rig", path)
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    k1, d1, k2, d2, r, t = (fs.getNode(key).mat() for key in (
        "aux1_camera_matrix", "aux1_distortion_coefficients", "aux2_camera_matrix",
        "aux2_distortion_coefficients", "aux2_R", "aux2_T"))
    size = tuple(truth.cameras["aux1"].model.image_size)
    r1, r2, p1, p2, *_ = cv2.stereoRectify(k1, d1, k2, d2, size, r, t, alpha=0)
    placed = expected_in_main(truth)
    in_main = np.array([5.0, -3.0, -60.0])  # mm: beside the pan axis
    rows = []
    for name, rect, proj in (("aux1", r1, p1), ("aux2", r2, p2)):
        h = proj @ np.append(rect @ placed[name].inverse().apply(in_main), 1.0)
        rows.append(h[1] / h[2])
    assert abs(rows[0] - rows[1]) < 1e-6


# --- ROS: camera_info of every camera, TF -------------------------------------------------

def test_ros_camera_info_of_every_camera(truth, tmp_path):
    folder = tmp_path / "camera_info"
    written = export(truth, "ros", folder, camera="all")
    assert sorted(p.name for p in written) == sorted(f"{n}.yaml" for n in ("main", *AUX))
    for name in ("main", *AUX):
        info = yaml.safe_load((folder / f"{name}.yaml").read_text())
        model = truth.cameras[name].model
        assert info["camera_name"] == name
        assert [info["image_width"], info["image_height"]] == list(model.image_size)
        assert np.abs(np.reshape(info["camera_matrix"]["data"], (3, 3))
                      - model.camera_matrix).max() < 1e-9
        assert np.abs(np.subtract(info["distortion_coefficients"]["data"],
                                  model.dist_coeffs)).max() < 1e-9


def test_ros_camera_info_writes_none_unless_every_one(truth, tmp_path):
    aux3 = truth.cameras["aux3"]
    thin_prism = replace(aux3.model, dist_coeffs=np.zeros(12))
    spoiled = replace(truth, cameras={**truth.cameras, "aux3": replace(aux3, model=thin_prism)})
    with pytest.raises(InputError, match="12 distortion coefficients"):
        export(spoiled, "ros", tmp_path / "camera_info", camera="all")
    assert not (tmp_path / "camera_info").exists()


def test_tf_launch_places_every_camera(truth, tmp_path):
    path = tmp_path / "rig_tf.launch.yaml"
    export(truth, "tf", path)
    nodes = [n["node"] for n in yaml.safe_load(path.read_text())["launch"]]
    expected = expected_in_main(truth)
    assert all(n["pkg"] == "tf2_ros" and n["exec"] == "static_transform_publisher"
               for n in nodes)
    seen = []
    for node in nodes:
        words = node["args"].split()
        args = dict(zip(words[::2], words[1::2], strict=True))
        assert args["--frame-id"] == "base"
        name = args["--child-frame-id"]
        seen.append(name)
        matrix = np.eye(4)
        matrix[:3, :3] = Rotation.from_quat(
            [float(args[f"--q{k}"]) for k in "xyzw"]).as_matrix()
        matrix[:3, 3] = [float(args[f"--{k}"]) for k in "xyz"]
        same_pose(matrix, expected[name])
    assert seen == ["main", *AUX]


# --- the command line ------------------------------------------------------------------------

def test_export_command_writes_each_rig_format(truth, tmp_path, capsys):
    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth)
    for fmt, name in (("urdf", "rig.urdf"), ("tf", "rig_tf.launch.yaml"),
                      ("kalibr", "camchain.yaml"), ("opencv-rig", "rig.xml")):
        assert main(["export", str(calib), "--format", fmt, "-o", str(tmp_path / name)]) == 0
        assert (tmp_path / name).is_file()
    capsys.readouterr()
    assert main(["export", str(calib), "--format", "ros", "--camera", "all", "-o",
                 str(tmp_path / "info"), "--json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["files"]) == 5
    code = main(["export", str(calib), "--format", "kalibr", "--camera", "aux1", "-o",
                 str(tmp_path / "x.yaml")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "whole rig" in err


# --- the application's export dialog -------------------------------------------------------

def test_export_dialog_writes_a_urdf_and_a_folder_of_camera_info(truth, tmp_path, qtbot):
    from app.gui.export_dialog import CHOICES, ExportDialog

    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth)
    dialog = ExportDialog(calib)
    qtbot.addWidget(dialog)
    offered = [dialog.format.itemData(i) for i in range(dialog.format.count())]
    assert offered == list(CHOICES) and {CHOICES[k].fmt for k in offered} == set(FORMATS)
    dialog.format.setCurrentIndex(offered.index("urdf"))
    assert not dialog.camera.isEnabled() and dialog.path_label.text() == "File"
    assert dialog.path.text() == str(tmp_path / "rig.urdf")
    assert dialog.export() and "Written" in dialog.status.text()
    assert load_urdf(tmp_path / "rig.urdf").actuated_joint_names == ["pan", "tilt"]
    dialog.format.setCurrentIndex(offered.index("ros-all"))
    assert dialog.path_label.text() == "Folder"
    dialog.path.setText(str(tmp_path / "info"))
    assert dialog.export() and "aux4.yaml" in dialog.status.text()
    assert sorted(p.name for p in (tmp_path / "info").iterdir()) == \
        sorted(f"{n}.yaml" for n in ("main", *AUX))
    dialog.format.setCurrentIndex(offered.index("kalibr"))
    dialog.path.setText(str(tmp_path / "no" / "such" / "camchain.yaml"))
    assert not dialog.export() and "does not exist" in dialog.status.text()


def test_export_dialog_refuses_stale_results_unless_asked(truth, tmp_path, qtbot):
    """After the main camera moved, the rig's URDF (which reads its registration and axes)
    is refused with the reason, and written once the operator ticks the box."""
    from app.gui.export_dialog import CHOICES, ExportDialog

    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth.after_camera_moved("main", "aligned on the stage"))
    dialog = ExportDialog(calib)
    qtbot.addWidget(dialog)
    dialog.format.setCurrentIndex(list(CHOICES).index("urdf"))
    assert not dialog.export() and not (tmp_path / "rig.urdf").exists()
    assert "stale since" in dialog.status.text() and "aligned on the stage" in dialog.status.text()
    dialog.allow_stale.setChecked(True)
    assert dialog.export() and (tmp_path / "rig.urdf").is_file()
    assert "Stale, written as asked: the main camera's registration; the turntable's axes" \
        in dialog.status.text()


def _shown_whole(dialog, label) -> bool:
    """`label`'s text is all visible: its wrapped text's height fits in the label, and the
    label lies inside the dialog above its buttons."""
    from app.gui.qt import QtWidgets

    buttons = dialog.findChild(QtWidgets.QDialogButtonBox)
    box = label.geometry()
    return (label.height() >= label.heightForWidth(label.width())
            and dialog.rect().contains(box) and box.bottom() < buttons.geometry().top())


def test_export_dialog_shows_a_long_refusal_whole(truth, tmp_path, qtbot):
    """Defect 12: a long refusal was clipped under the dialog's buttons; the dialog grows
    to show it whole, wrapped."""
    from app.gui.export_dialog import CHOICES, ExportDialog

    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth.after_camera_moved("main", "aligned on the stage, " * 8))
    dialog = ExportDialog(calib)
    qtbot.addWidget(dialog)
    dialog.show()
    qtbot.waitExposed(dialog)
    dialog.format.setCurrentIndex(list(CHOICES).index("urdf"))
    assert not dialog.export() and "stale since" in dialog.status.text()
    assert len(dialog.status.text()) > 200
    qtbot.wait(50)
    assert dialog.status.wordWrap() and _shown_whole(dialog, dialog.status)


def test_export_dialog_forgets_a_refusal_when_the_choice_changes(truth, tmp_path, qtbot):
    """Defect 12: a refusal stayed after the format (or the file) changed."""
    from app.gui.export_dialog import CHOICES, ExportDialog

    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth)
    dialog = ExportDialog(calib)
    qtbot.addWidget(dialog)
    dialog.format.setCurrentIndex(list(CHOICES).index("kalibr"))
    dialog.path.setText(str(tmp_path / "no" / "such" / "camchain.yaml"))
    assert not dialog.export() and "does not exist" in dialog.status.text()
    dialog.format.setCurrentIndex(list(CHOICES).index("urdf"))
    assert dialog.status.text() == ""
    dialog.path.setText(str(tmp_path / "no" / "such" / "rig.urdf"))
    assert not dialog.export() and "does not exist" in dialog.status.text()
    dialog.path.setText(str(tmp_path / "rig.urdf"))
    assert dialog.status.text() == ""


@pytest.mark.parametrize("choice", ["opencv-rig", "opencv"])
def test_export_dialog_refuses_an_opencv_file_named_as_another_format(truth, tmp_path, qtbot,
                                                                     choice):
    """Defect 12: the OpenCV formats wrote YAML into rig_stale.urdf; a file name whose
    extension is not one OpenCV writes by is refused in one sentence, nothing written."""
    from app.gui.export_dialog import CHOICES, ExportDialog

    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth)
    dialog = ExportDialog(calib)
    qtbot.addWidget(dialog)
    dialog.format.setCurrentIndex(list(CHOICES).index(choice))
    dialog.path.setText(str(tmp_path / "rig_stale.urdf"))
    assert not dialog.export() and not (tmp_path / "rig_stale.urdf").exists()
    said = dialog.status.text()
    assert "OpenCV cannot write this file (use .yaml, .yml, .xml or .json)" in said
    assert "rig_stale.urdf" in said and len(said.splitlines()) == 1
    dialog.path.setText(str(tmp_path / "rig.XML"))
    assert dialog.export() and (tmp_path / "rig.XML").is_file()


def test_export_refuses_an_opencv_file_of_another_extension(truth, tmp_path, capsys):
    """The command line as the dialog: `--format opencv-rig -o rig.urdf` is refused."""
    calib = tmp_path / "calibration.yaml"
    save_calibration(calib, truth)
    code = main(["export", str(calib), "--format", "opencv-rig", "-o", str(tmp_path / "r.urdf")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.splitlines()) == 1 and "OpenCV cannot write this file" in err
    assert not (tmp_path / "r.urdf").exists()
    for name in ("r.yaml", "r.json.gz"):
        assert main(["export", str(calib), "--format", "opencv-rig",
                     "-o", str(tmp_path / name)]) == 0


# --- and back in ----------------------------------------------------------------------------

@pytest.mark.parametrize("fmt, name, camera", [
    ("kalibr", "camchain.yaml", None), ("opencv-rig", "rig.json", None),
    ("opencv", "main.xml", "main"), ("ros", "aux3.yaml", "aux3")])
def test_what_rotvis_exports_comes_back_in_as_it_went_out(truth, tmp_path, fmt, name, camera):
    """Every format rotvis writes and reads (`--calib`): the intrinsics, and the rig's
    poses where the format places the cameras, come back to 1e-9."""
    from core.formats.given import read_given_calibration

    path = tmp_path / name
    export(truth, fmt, path, camera)
    back = read_given_calibration(path, unnamed=camera)
    names = [camera] if camera else ["main", *AUX]
    assert sorted(back.cameras) == sorted(names)
    for n in names:
        model, given = back.cameras[n].model, truth.cameras[n].model
        assert np.abs(model.camera_matrix - given.camera_matrix).max() < 1e-9
        assert np.abs(model.dist_coeffs[:4] - given.dist_coeffs[:4]).max() < 1e-12
        assert model.image_size == given.image_size
        assert back.cameras[n].provenance.imported_from.format == fmt
    if camera is None:
        for n in AUX[1:]:
            pose, real = back.rig.cameras[n].pose, truth.rig.cameras[n].pose
            assert np.abs(pose.t - real.t).max() < 1e-9 and np.abs(pose.R - real.R).max() < 1e-12
        main_pose, real = back.registration.main.pose, truth.registration.main.pose
        assert np.abs(main_pose.t - real.t).max() < 1e-9
