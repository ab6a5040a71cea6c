"""The axes wizard taking seed 001's procedure on the rig's turntable (the simulated rig,
offscreen): rig shots, the register shots, the pan and tilt sweeps turned and taken by
the rig's cameras, the four views shown as they come, the rig and the axes fitted on the
cameras' intrinsics from calibration.yaml (`procedure_on_the_turntable`, which the
operator's whole chain in tests/test_gui_calibration.py takes after the main camera has
moved); and, with an intrinsics missing, the one sentence that says so and nothing
started."""

from __future__ import annotations

import time

import pytest
import yaml

from core.acquisition.sequences import angle_range
from core.calibration.document import load_calibration
from core.formats.imageset import load_imageset
from core.geometry.kinematics import miss_distance_mm, skew_angle_deg

CAMERAS = ("main", "aux1", "aux2", "aux3", "aux4")
# fewer angles than seed 001's (about 100 images instead of 400): rig shots closing the
# ring of neighbours (aux3-aux4, aux1-aux4, aux1-aux2, aux2-aux3), sweeps of coarser steps
QUICK = {"rig_pan_deg": [-135.0, -45.0, 45.0, 135.0], "rig_tilt_deg": [-10.0],
         "pan_sweep_deg": angle_range(-180, 150, 30), "tilt_sweep_deg": angle_range(-40, 40, 10)}


def procedure_on_the_turntable(window, qtbot):
    """Seed 001's procedure (QUICK) taken on the rig's turntable with the cameras'
    intrinsics in calibration.yaml, fitted and shown; every step of it checked."""
    wizard = window.open_axes()
    source = wizard.page(0)
    assert source.simulated.isChecked()  # on the simulated rig: its whole scenario first
    source.turntable.setChecked(True)
    assert source.note.text() == "" and not source.boards.isHidden()
    wizard.procedure = dict(QUICK)
    started = time.monotonic()
    wizard.next()
    fit = wizard.page(1)
    assert wizard.currentId() == 1 and fit.worker is not None
    qtbot.waitUntil(lambda: fit.bar.value() > 0, timeout=60000)
    qtbot.waitUntil(lambda: wizard.currentId() == 2 or not fit.cancel_button.isEnabled(),
                    timeout=300000)
    assert wizard.currentId() == 2, fit.status.text()
    print(f"the turntable's procedure, taken and fitted: {time.monotonic() - started:.1f} s")

    # the frames on disk: every camera of every shot, at the turntable's readings
    sequence, folder = fit.sequence, fit.folder
    assert folder.parent == window.project / "sets" and folder.name.startswith("axes-")
    imageset = load_imageset(folder / "imageset.yaml")
    assert "simulated" in imageset.extra
    assert len(imageset.frames) == sum(len(s.cameras) for s in sequence.shots) == 61
    assert all(imageset.path_of(f.image).stat().st_size > 1000 for f in imageset.frames)
    planned = {s.image(c): s for s in sequence.shots for c in s.cameras}
    for frame in imageset.frames:
        shot = planned[frame.image]
        assert (frame.role, frame.target, frame.shot) == (shot.role, shot.target, shot.index)
        assert frame.pan_deg == pytest.approx(shot.pan_deg, abs=1e-6)
        assert frame.tilt_deg == pytest.approx(shot.tilt_deg, abs=1e-6)
    assert {(f.camera, f.target) for f in imageset.frames_of("register")} == {
        ("main", "ref"), ("aux1", "ref")}
    # the four views showed the images as they came
    assert all(not p.pixmap().isNull() for p in fit.views.pictures.values())

    results = wizard.page(2)
    assert "from perpendicular to pan" in results.summary.text()
    assert "The board was not found in" not in results.summary.text()  # all in view
    assert results.views.count() == 4
    assert all(not p.pixmap().isNull() for p in results.views.pictures.values())
    saved = yaml.safe_load((window.project / "calibration.yaml").read_text())
    table = window.devices.rig.turntable
    assert saved["turntable"]["frame"] == "main"
    written = load_calibration(window.project / "calibration.yaml")
    assert written.turntable.provenance.simulated and written.registration.provenance.simulated
    assert written.turntable.provenance.by == "the axes wizard"
    assert abs(written.turntable.skew_deg - skew_angle_deg(table.pan, table.tilt)) < 0.02
    assert abs(written.turntable.miss_distance_mm - miss_distance_mm(table.pan, table.tilt)) < 0.5
    assert saved["main_in_reference"]["shots"] == 12  # the reference board's places
    for name in CAMERAS:  # the intrinsics given are kept, the poses added
        assert saved["cameras"][name]["camera_matrix"]
    assert {"aux2", "aux3", "aux4"} <= {n for n, c in saved["cameras"].items()
                                        if "pose_in_reference" in c}
    assert "axes: skew" in window.log_pane.toPlainText()
    return wizard


def _in_view(rig, shot, camera: str) -> bool:
    """Whether every point of the shot's board projects into `camera`'s image, in front
    of it, at the shot's readings on the twin `rig`."""
    import numpy as np

    placed = rig.targets[shot.target]
    pose = rig.board_in_camera(camera, rig.board_in_world(shot.target, shot.pan_deg,
                                                          shot.tilt_deg),
                               shot.pan_deg, shot.tilt_deg)
    points = pose.apply(placed.target.object_points())
    model = rig.cameras[camera].model
    uv = model.project(points)
    width, height = model.image_size
    return bool(np.all(points[:, 2] > 0) and np.all(uv >= 0)
                and np.all(uv <= [width - 1, height - 1]))


def test_the_procedure_on_the_simulated_rig_plans_frames_that_see_the_board(
        window, twin_intrinsics):
    """Seed 001's procedure as the wizard plans it on the simulated rig: each camera
    takes the shots at which it sees the whole board, projected (the main camera where
    its stage put it); every auxiliary camera takes part in the rig shots and the
    sweeps. (Every camera took every shot: the board was lost in 255 of 406 images.)"""
    twin_intrinsics(CAMERAS)
    window.devices.stage.move_to("x", -20.0)  # the main camera off its place
    wizard = window.open_axes()
    source = wizard.page(0)
    source.turntable.setChecked(True)
    sequence = wizard.page(1).procedure(source)
    rig = window.devices.rig_as_it_stands()
    frames = [(shot, camera) for shot in sequence.shots for camera in shot.cameras]
    lost = [(shot.role, shot.pan_deg, shot.tilt_deg, camera) for shot, camera in frames
            if not _in_view(rig, shot, camera)]
    assert not lost, f"{len(lost)} of {len(frames)} planned frames without the board: {lost[:5]}"
    # of 406 had every camera taken every shot (and one register shot, not twelve); with
    # the camera moved 20 mm, one of the reference board's twelve places is out of its view
    assert len(frames) == 140
    takers = {role: {c for s in sequence.shots if s.role == role for c in s.cameras}
              for role in ("rig", "axis-pan", "axis-tilt")}
    assert takers == {"rig": set(CAMERAS[1:]), "axis-pan": set(CAMERAS[1:]),
                      "axis-tilt": {"aux1"}}  # the board faces aux1 at pan 0
    assert all(len(s.cameras) >= 2 for s in sequence.shots if s.role == "rig")
    assert len([s for s in sequence.shots if s.role == "axis-tilt"]) == 17  # none lost
    register = [s for s in sequence.shots if s.role == "register"]
    assert all(s.cameras == ("main", "aux1") for s in register)
    assert len({s.place for s in register}) == len(register) == 11
    wizard.reject()


def test_the_whole_procedure_on_the_simulated_rig_finds_the_board_in_its_images(
        window, qtbot, twin_intrinsics):
    """Seed 001's whole procedure taken by the wizard on the simulated rig: the board is
    found in (nearly) every image it takes (it was lost in 255 of 406), the reference
    board is moved to each of its twelve places for the register shots, and the axes
    come out where the twin has them, in the reference camera and in the main camera
    as certain as the batch's on a good plan (0.003 deg, 0.01 mm; with one register
    shot, 0.016 deg and 0.19 mm in the main camera)."""
    from core.procedures.axes import direction_error_deg, position_error_mm

    twin_intrinsics(CAMERAS)
    wizard = window.open_axes()
    wizard.page(0).turntable.setChecked(True)
    started = time.monotonic()
    wizard.next()
    fit = wizard.page(1)
    qtbot.waitUntil(lambda: wizard.currentId() == 2 or not fit.cancel_button.isEnabled(),
                    timeout=900000)
    assert wizard.currentId() == 2, fit.status.text()
    _, batch = fit.result
    detections = [d for step in ("rig", "axes") for d in batch.steps[step].detections]
    found = sum(d.found for d in detections)
    print(f"the procedure on the simulated rig: {time.monotonic() - started:.0f} s, the "
          f"board found in {found} of {len(detections)} images")
    assert found >= 0.95 * len(detections)
    assert "The board was not found in" not in wizard.page(2).summary.text()
    register = [s for s in fit.sequence.shots if s.role == "register"]
    assert [s.place for s in register] == list(range(1, 13))
    saved = yaml.safe_load((window.project / "calibration.yaml").read_text())
    assert saved["main_in_reference"]["shots"] == 12
    calibration = load_calibration(window.project / "calibration.yaml")
    table, rig = calibration.turntable, window.devices.rig
    into_reference = rig.camera_in_world("aux1").inverse()  # the world is main at zero
    for axes, into in ((table.in_reference, into_reference), (table.axes, None)):
        for name in ("pan", "tilt"):
            axis, real = getattr(axes, name), getattr(rig.turntable, name)
            real = real if into is None else real.moved(into)
            off_deg, off_mm = direction_error_deg(axis.axis, real), position_error_mm(
                axis.axis, real)
            print(f"  {name} in {axes.frame}: ± {axis.direction_std_deg:.4f} deg (off by "
                  f"{off_deg:.4f}), ± {axis.point_std_mm:.3f} mm (off by {off_mm:.3f})")
            assert off_deg < 3 * axis.direction_std_deg and off_mm < 3 * axis.point_std_mm
            assert axis.direction_std_deg < 0.003 and axis.point_std_mm < 0.01
    wizard.reject()


def test_a_missing_intrinsics_says_so_and_starts_nothing(window, qtbot, twin_intrinsics):
    wizard = window.open_axes()
    source = wizard.page(0)
    source.turntable.setChecked(True)  # no calibration.yaml at all
    assert "main, aux1, aux2, aux3, aux4" in source.note.text()
    twin_intrinsics(("main", "aux1", "aux3"))
    wizard.next()  # the file is read again
    text = source.note.text()
    assert text.startswith("calibration.yaml has no intrinsics for aux2, aux4:")
    assert "intrinsics wizard" in text
    assert "\n" not in text and text.endswith(".") and ". " not in text  # one sentence
    assert wizard.currentId() == 0 and wizard.page(1).worker is None
    assert not list(window.project.glob("sets/axes-*"))
    assert window.pool.activeThreadCount() == 0
    source.simulated.setChecked(True)  # the note is about the turntable only
    assert source.note.text() == ""
    twin_intrinsics(CAMERAS)
    source.turntable.setChecked(True)
    assert source.note.text() == "" and source.validatePage()


def test_beside_a_foreign_calibration_yaml_the_note_names_the_file_in_use(window):
    """calibration.yaml is another program's: the results go to calibration-1.yaml beside
    it, and the missing intrinsics are said of that file (the note named
    calibration.yaml, which the application does not read)."""
    (window.project / "calibration.yaml").write_text("%YAML:1.0\ncamera_matrix: []\n")
    wizard = window.open_axes()
    source = wizard.page(0)
    source.turntable.setChecked(True)
    assert source.note.text().startswith("calibration-1.yaml has no intrinsics for main, "
                                         "aux1, aux2, aux3, aux4:")
    wizard.reject()


@pytest.mark.small_rig
def test_the_procedure_through_five_emulated_basler_cameras(window, qtbot, twin_intrinsics):
    """The operator gives the five emulated Basler cameras (pylon's emulator, shown the
    twin) their roles in the hardware dialog, then takes seed 001's procedure in the
    wizard through the real pylon API: the axes where the twin has them, within their
    sigma."""
    pytest.importorskip("pypylon", reason="the basler extra (pypylon) is not installed")
    from core.procedures.axes import direction_error_deg, position_error_mm
    from tests.test_hardware_dialog import select

    dialog = window.open_hardware()
    qtbot.waitUntil(lambda: dialog._searches == 0, timeout=20000)
    for k, name in enumerate(CAMERAS):
        select(dialog, f"0815-000{k}")
        dialog.assign(name)
    with qtbot.waitSignal(window.connection_tried, timeout=20000):
        dialog.accept()
    assert all(spec == {"backend": "pylon", "serial": f"0815-000{k}", "twin_feed": True}
               for k, spec in enumerate(window.devices.config.cameras.values()))
    assert window.devices.camera("aux1", "board").pylon.device_class == "BaslerCamEmu"
    twin_intrinsics(CAMERAS)
    procedure_on_the_turntable(window, qtbot)
    found = load_calibration(window.project / "calibration.yaml").turntable
    table = window.devices.rig.turntable
    for name in ("pan", "tilt"):
        axis, real = getattr(found.axes, name), getattr(table, name)
        assert direction_error_deg(axis.axis, real) < 3 * axis.direction_std_deg
        assert position_error_mm(axis.axis, real) < 3 * axis.point_std_mm
