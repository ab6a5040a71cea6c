"""The hardware dialog's cameras: the USB and emulated cameras of both backends listed
as it opens (pylon's five emulated Basler cameras, tests/conftest.py; the three devices
of the genicam wheel's viky producer), never the network unless asked; a found camera
given to a role with its options, checked on OK; one frame shown; the configuration
read back by the dialog. And the rig's devices (`devices.rig_devices.RigDevices`) on
pylon's emulator: its cameras, and five of them shown the twin."""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

from app.gui.qt import QtCore, QtWidgets
from core.acquisition.hardware import hardware_from_document, simulated_hardware
from devices.rig_devices import connect

pytest.importorskip("pypylon", reason="the basler extra (pypylon) is not installed")
genicam = pytest.importorskip("genicam", reason="the genicam extra is not installed")
pytest.importorskip("harvesters.core", reason="the genicam extra is not installed")

SERIALS = [f"0815-000{k}" for k in range(5)]  # the emulator's cameras
VIKY = os.path.join(os.path.dirname(genicam.__file__), "viky.cti")
ROLES = ("main", "aux1", "aux2", "aux3", "aux4")


@pytest.fixture(autouse=True)
def producers(monkeypatch):
    """The GenTL producers the dialog finds: the viky producer's folder's only."""
    monkeypatch.setenv("GENICAM_GENTL64_PATH", os.path.dirname(VIKY))


@pytest.fixture(autouse=True)
def transport_layers(monkeypatch):
    """pylon's transport layers asked for, in order; the GigE one is never created (pylon
    is told there is none: no broadcast even if a test asked)."""
    from pypylon import pylon

    asked = []
    factory_class = type(pylon.TlFactory.GetInstance())
    create = factory_class.CreateTl

    def create_tl(self, device_class):
        asked.append(device_class)
        return None if device_class == "BaslerGigE" else create(self, device_class)

    monkeypatch.setattr(factory_class, "CreateTl", create_tl)
    return asked


def opened(qtbot, config=None):
    """The hardware dialog on `config` (the simulated rig's by default), shown, its
    search for cameras done."""
    from app.gui.hardware_dialog import HardwareDialog

    dialog = HardwareDialog(config or simulated_hardware())
    qtbot.addWidget(dialog)
    dialog.show()
    qtbot.waitUntil(lambda: dialog._searches == 0, timeout=20000)
    return dialog


def select(dialog, serial: str, backend: str = "pylon") -> dict:
    """Select the found camera `serial` of `backend` in the dialog's list."""
    for row in range(dialog.found.count()):
        camera = dialog.found.item(row).data(QtCore.Qt.UserRole)
        if camera["serial"] == serial and camera["backend"] == backend:
            dialog.found.setCurrentRow(row)
            return camera
    raise AssertionError(f"{backend} {serial} is not listed")


def show_frame(dialog, qtbot) -> None:
    with qtbot.waitSignal(dialog.framed, timeout=20000):
        qtbot.mouseClick(dialog.frame_button, QtCore.Qt.LeftButton)


def test_the_cameras_of_both_backends_are_listed_without_the_network(qtbot,
                                                                      transport_layers):
    from devices.cameras.pylon import LOCAL_CLASSES

    dialog = opened(qtbot)
    found = [dialog.found.item(row).data(QtCore.Qt.UserRole)
             for row in range(dialog.found.count())]
    basler = [c for c in found if c["backend"] == "pylon"]
    assert [c["serial"] for c in basler if c["device_class"] == "BaslerCamEmu"] == SERIALS
    assert {c["device_class"] for c in basler} <= set(LOCAL_CLASSES)
    viky = [c for c in found if c["backend"] == "genicam"]
    assert [(c["serial"], c["producer"]) for c in viky] == [(s, VIKY) for s in "012"]
    assert dialog.found.item(0).text() == "Basler Emulation (0815-0000)"
    assert "BaslerCamEmu" in transport_layers and "BaslerGigE" not in transport_layers
    assert "network ones not looked for" in dialog.found_status.text()
    # every role's list offers them
    offered = [dialog.choices["aux3"].itemText(i) for i in range(dialog.choices["aux3"].count())]
    assert {c["label"] for c in found} <= set(offered)
    assert dialog.network_button.isEnabled()  # pressed only by the operator


def test_the_search_leaves_the_ui_thread_free(qtbot):
    """The dialog is built in well under the search's second (pylon's first listing
    loads pylon, ~0.5 s; the genicam producer's ~0.4 s): the search runs beside it."""
    import time

    from app.gui.hardware_dialog import HardwareDialog

    started = time.perf_counter()
    dialog = HardwareDialog(simulated_hardware())
    built_s = time.perf_counter() - started
    qtbot.addWidget(dialog)
    assert dialog._searches == 1 and dialog.found.count() == 0  # still looking
    qtbot.waitUntil(lambda: dialog._searches == 0, timeout=20000)
    assert dialog.found.count() == 8
    assert built_s < 0.5


def test_an_emulated_camera_given_to_aux2_is_the_rigs_and_grabs_12_bits(qtbot):
    dialog = opened(qtbot)
    select(dialog, "0815-0002")
    dialog.assign_role.setCurrentText("aux2")
    qtbot.mouseClick(dialog.assign_button, QtCore.Qt.LeftButton)
    assert dialog.choices["aux2"].currentText() == "Basler Emulation (0815-0002)"
    assert dialog.exposures["aux2"].isEnabled() and not dialog.sources["aux2"].isEnabled()
    dialog.pixel_formats["aux2"].setCurrentText("Mono12")
    dialog.exposures["aux2"].setText("8000")
    assert dialog.emulated_twin.isChecked()  # by default the emulator shows the twin
    assert dialog.chosen().cameras["aux2"]["twin_feed"] is True
    dialog.emulated_twin.setChecked(False)  # here its own test pattern
    dialog.accept()
    assert dialog.result() == QtWidgets.QDialog.Accepted and not dialog.error.text()
    assert dialog.config.cameras["aux2"] == {"backend": "pylon", "serial": "0815-0002",
                                             "pixel_format": "Mono12", "exposure_us": 8000.0}
    assert dialog.config.cameras["aux1"] == {"backend": "twin"}  # the others as they were
    devices = connect(dialog.config)
    try:
        camera = devices.camera("aux2", "board")
        assert devices.camera("aux2", "ref") is camera  # one device for every wizard
        grab = camera.grab()
        assert grab.image.dtype == np.uint16 and grab.image.max() > 255
        assert not devices.is_twin("aux2")
    finally:
        devices.close()


def test_a_wrong_value_is_refused_in_one_sentence_and_nothing_kept(qtbot):
    dialog = opened(qtbot)
    before = dialog.config
    select(dialog, "0815-0002")
    dialog.assign("aux2")
    dialog.exposures["aux2"].setText("-5")
    dialog.accept()
    assert dialog.result() != QtWidgets.QDialog.Accepted and dialog.isVisible()
    said = dialog.error.text()
    assert "cameras.aux2.exposure_us" in said and "-5" in said and "\n" not in said
    assert dialog.config is before
    dialog.exposures["aux2"].setText("8000")
    dialog.triggers["aux2"].setCurrentText("line2")
    dialog.gains["aux2"].setText("loud")
    dialog.accept()
    assert "gain_db" in dialog.error.text() and dialog.config is before


def test_a_frame_of_the_selected_camera_is_shown(qtbot, tmp_path):
    dialog = opened(qtbot)
    select(dialog, "1", backend="genicam")
    show_frame(dialog, qtbot)
    assert not dialog.frame.pixmap().isNull()
    assert "Viky (1): 400 × 400 px, 8 bits" in dialog.frame_caption.text()
    select(dialog, "0815-0003")
    dialog.assign("aux4")
    dialog.pixel_formats["aux4"].setCurrentText("Mono12")  # the role's settings are used
    show_frame(dialog, qtbot)
    pixmap = dialog.frame.pixmap()
    assert not pixmap.isNull() and max(pixmap.width(), pixmap.height()) == 304
    assert dialog.frame_caption.text().endswith("16 bits (shown as 8)")
    dialog.exposures["aux4"].setText("-1")
    show_frame(dialog, qtbot)  # a wrong setting: its sentence in place of the frame
    assert "exposure_us" in dialog.frame_caption.text() and dialog.frame.pixmap().isNull()
    dialog.exposures["aux4"].setText("")
    show_frame(dialog, qtbot)
    assert not dialog.frame.pixmap().isNull()
    assert dialog.grab().save(str(tmp_path / "hardware_dialog.png"))


def test_the_configuration_reads_back_through_the_dialog(qtbot):
    config = hardware_from_document({
        "rotvis_hardware": 1,
        "turntable": {"driver": "sim", "port": "", "axes": {"pan": "pan", "tilt": "tilt"}},
        "cameras": {"main": {"backend": "genicam", "producer": VIKY, "serial": "0"},
                    "aux1": {"backend": "pylon", "serial": "0815-0001", "pixel_format": "Mono8",
                             "gain_db": 2, "trigger": "software", "timeout_s": 5},
                    "aux2": {"backend": "opencv", "source": "0"}}})
    dialog = opened(qtbot, config)
    assert dialog.chosen() == config  # nothing changed, nothing lost (timeout_s too)
    assert dialog.choices["aux1"].currentText() == "Basler Emulation (0815-0001)"
    assert dialog.choices["aux3"].currentText() == "—"
    dialog.exposures["main"].setText("1500")
    dialog.triggers["aux1"].setCurrentText("line1")
    select(dialog, "2", backend="genicam")
    dialog.assign("aux3")
    dialog.accept()
    changed = dialog.config
    assert changed.cameras["main"] == {"backend": "genicam", "producer": VIKY, "serial": "0",
                                       "exposure_us": 1500.0, "trigger": "free-run",
                                       "timeout_s": 2.0}
    assert changed.cameras["aux1"]["trigger"] == "line1"
    assert changed.cameras["aux1"]["timeout_s"] == 5
    assert changed.cameras["aux3"]["serial"] == "2"
    again = opened(qtbot, changed)
    assert again.exposures["main"].text() == "1500"
    assert again.triggers["aux1"].currentText() == "line1"
    assert again.choices["aux3"].currentText() == "Machine Vision Games Ltd. Viky (2)"
    assert again.chosen() == changed


def test_a_configured_camera_that_is_not_found_stays(qtbot):
    config = hardware_from_document({
        "rotvis_hardware": 1,
        "turntable": {"driver": "sim", "port": "", "axes": {"pan": "pan"}},
        "cameras": {"main": {"backend": "pylon", "ip": "192.168.3.7", "exposure_us": 900}}})
    dialog = opened(qtbot, config)
    assert dialog.choices["main"].currentText() == "pylon 192.168.3.7 (as configured)"
    assert dialog.chosen() == config


def test_without_the_extras_the_list_names_them_and_the_rest_works(qtbot, monkeypatch):
    monkeypatch.setitem(sys.modules, "pypylon", None)  # as if neither were installed
    monkeypatch.setitem(sys.modules, "harvesters.core", None)
    dialog = opened(qtbot)
    said = dialog.found_status.text()
    assert "0 cameras found" in said
    assert "pip install 'rotvis[basler]'" in said and "pip install 'rotvis[genicam]'" in said
    assert dialog.found.count() == 0 and not dialog.frame_button.isEnabled()
    dialog.choices["aux1"].setCurrentText("OpenCV (index, stream or file)")
    dialog.sources["aux1"].setText("2")
    dialog.accept()
    assert dialog.config.cameras["aux1"] == {"backend": "opencv", "source": "2"}


def test_five_emulated_cameras_shown_the_twin_at_the_turntables_reading():
    """Every role a pylon camera with twin_feed, on the twin's turntable and stage: a
    role's camera renders the twin's camera of that name at the turntable's reading
    (the main one riding the stage), through the emulated Basler camera; the same
    corners as the twin's own camera finds there."""
    from core.detection.points import detect_target
    from devices.cameras.twin import TwinLiveCamera

    doc = simulated_hardware().to_document()
    doc["cameras"] = {name: {"backend": "pylon", "serial": serial, "twin_feed": True,
                             "pixel_format": "Mono8"}
                      for name, serial in zip(ROLES, SERIALS, strict=True)}
    config = hardware_from_document(doc)
    assert config.simulated
    devices = connect(config)
    try:
        devices.turntable.move_to(devices.pan_axis, 4.0)
        devices.turntable.move_to(devices.turntable_axes["tilt"], -2.0)
        devices.stage.move_to("x", 3.0)
        assert all(devices.is_twin(name) for name in ROLES)
        for name, target, on_stage in (("aux1", "board", False), ("main", "wall", True)):
            board = devices.rig.targets[target].target
            fed = devices.camera(name, target)
            assert devices.camera(name, target) is fed
            assert fed.pylon.name.startswith(f"pylon camera {SERIALS[ROLES.index(name)]}")
            image = fed.grab().image
            twin = TwinLiveCamera(name, target, devices.turntable, devices.turntable_axes,
                                  rig=devices.rig, stage=devices.stage if on_stage else None,
                                  stage_axes=devices.stage_axes if on_stage else None)
            expected = twin.grab().image
            assert image.shape == expected.shape and image.dtype == np.uint8
            found, truth = detect_target(image, board), detect_target(expected, board)
            assert np.array_equal(found.ids, truth.ids)
            assert np.abs(found.points_px - truth.points_px).max() < 0.05
        # one pylon device for every target it is shown, and by hand (intrinsics)
        assert devices.camera("aux1", "ref").pylon is devices.camera("aux1", "board").pylon
        held = devices.camera("aux1", "board", held_by_hand=True)
        assert held.pylon is devices.camera("aux1", "board").pylon
        assert held.grab().image.shape[::-1] == held.image_size()
    finally:
        devices.close()
