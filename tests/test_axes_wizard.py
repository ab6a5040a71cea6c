"""The axes wizard taking seed 001's procedure on the rig's turntable (the simulated rig,
offscreen): rig shots, the register shot, the pan and tilt sweeps turned and taken by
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
    assert len(imageset.frames) == sum(len(s.cameras) for s in sequence.shots) == 102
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
    assert "The board was not found in" in results.summary.text()  # cameras looking away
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
    assert saved["main_in_reference"]["shots"] == 1
    for name in CAMERAS:  # the intrinsics given are kept, the poses added
        assert saved["cameras"][name]["camera_matrix"]
    assert {"aux2", "aux3", "aux4"} <= {n for n, c in saved["cameras"].items()
                                        if "pose_in_reference" in c}
    assert "axes: skew" in window.log_pane.toPlainText()
    return wizard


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
