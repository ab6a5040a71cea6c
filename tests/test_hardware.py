"""The hardware configuration: read back what it writes, say where a mistake is, and
open its devices (the emulated controller on a real pseudo-terminal, the twin)."""

from __future__ import annotations

import pytest

from core.acquisition.hardware import hardware_from_document, simulated_hardware
from core.errors import InputError
from devices.emulators.grbl import GrblEmulator
from devices.emulators.pi_gcs import PiGcsEmulator
from devices.emulators.pty_server import PtyServer
from devices.rig_devices import connect


def test_the_simulated_rig_reads_back_and_says_so():
    config = simulated_hardware()
    assert config.simulated
    again = hardware_from_document(config.to_document())
    assert again == config and again.describe().startswith("turntable sim (pan pan")


@pytest.mark.parametrize("change, words", [
    (lambda d: d.pop("turntable"), "turntable: needs a driver"),
    (lambda d: d["turntable"].update(axes={"tilt": "2"}), "name the controller's pan axis"),
    (lambda d: d["turntable"].update(axes={"roll": "3"}), "map pan, tilt"),
    (lambda d: d.update(cameras={}), "name at least one camera"),
    (lambda d: d["cameras"].update(main={"backend": "gige"}), "cameras.main"),
    (lambda d: d["cameras"].update(main={"backend": "opencv"}), "needs a source"),
    (lambda d: d.update(rotvis_hardware=7), "newer rotvis"),
])
def test_mistakes_are_named_with_their_place(change, words):
    doc = simulated_hardware().to_document()
    change(doc)
    with pytest.raises(InputError, match=words):
        hardware_from_document(doc, "settings")


def test_a_real_controller_and_twin_cameras_at_its_angles():
    with PtyServer(PiGcsEmulator()) as server:
        config = hardware_from_document({
            "rotvis_hardware": 1,
            "turntable": {"driver": "pi-gcs", "port": server.port,
                          "axes": {"pan": "1", "tilt": "2"}},
            "cameras": {"main": {"backend": "twin"}}})
        assert not config.simulated
        devices = connect(config)
        try:
            for axis in devices.turntable_axes.values():
                devices.turntable.home(axis)
            devices.turntable.move_to(devices.pan_axis, 30.0)
            camera = devices.camera("main", "board")
            assert camera.angles() == pytest.approx((30.0, 0.0))
            with pytest.raises(InputError, match="no camera 'aux9'"):
                devices.camera("aux9", "board")
        finally:
            devices.close()


def _grbl_turntable(port: str, pan: str, tilt: str):
    return hardware_from_document({
        "rotvis_hardware": 1,
        "turntable": {"driver": "grbl", "port": port, "axes": {"pan": pan, "tilt": tilt}},
        "cameras": {"main": {"backend": "twin"}}})


def test_a_grbl_turntable_with_pan_on_a_of_four_axes():
    with PtyServer(GrblEmulator(axes=4)) as server:
        devices = connect(_grbl_turntable(server.port, "A", "Y"))
        try:
            devices.turntable.home()
            devices.turntable.move_to(devices.pan_axis, -30.0)
            assert devices.camera("main", "board").angles() == pytest.approx((-30.0, 0.0))
            assert server.emulator.position() == [0.0, 0.0, 0.0, -30.0]
        finally:
            devices.close()


def test_an_axis_the_controller_has_not_is_said_at_connect():
    with PtyServer(GrblEmulator()) as server:
        with pytest.raises(InputError) as raised:
            connect(_grbl_turntable(server.port, "A", "Y"))
        assert str(raised.value) == (f"grbl at {server.port}: the pan axis 'A' is none of "
                                     "its axes (it reports X, Y, Z)")
        connect(_grbl_turntable(server.port, "X", "Y")).close()  # the port was let go


def test_an_unknown_driver_opens_nothing():
    doc = simulated_hardware().to_document()
    doc["stage"]["driver"] = "no-such"
    with pytest.raises(InputError, match="unknown driver 'no-such'"):
        connect(hardware_from_document(doc))


def test_one_rule_marks_images_simulated_in_every_front_end():
    """The twin's turntable turned them, or a twin's camera took them: simulated; real
    controllers and real cameras: not (the command line's acquire and the wizards ask
    the same function)."""
    from core.acquisition.hardware import hardware_from_document, images_simulated

    def rig(driver, backend):
        return hardware_from_document({
            "rotvis_hardware": 1,
            "turntable": {"driver": driver, "port": "" if driver == "sim" else "/dev/ttyUSB0",
                          "axes": {"pan": "1", "tilt": "2"}},
            "cameras": {"main": {"backend": backend, "source": 0}}})

    assert rig("sim", "opencv").takes_simulated(["main"])  # a real camera on the twin's table
    assert rig("pi-gcs", "twin").takes_simulated(["main"])
    assert not rig("pi-gcs", "opencv").takes_simulated(["main"])
    assert images_simulated("grbl", [{"backend": "opencv"}, {"backend": "twin"}])
    assert not images_simulated("grbl", [])
    assert images_simulated("grbl", [{"backend": "pylon", "serial": "0815-0000",
                                      "twin_feed": True}])  # the emulator shown the twin
    assert not images_simulated("grbl", [{"backend": "pylon", "serial": "0815-0000"}])
