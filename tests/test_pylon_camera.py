"""Basler cameras through pylon, on pylon's camera emulator (five of them, device class
BaslerCamEmu: tests/conftest.py): listing without the network, opening by serial, the
software trigger, failed buffers, a camera gone mid-sequence, 12-bit frames, and the
simulated rig served through five emulated cameras from `rotvis acquire` to `rotvis
batch`."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

pytest.importorskip("pypylon", reason="the basler extra (pypylon) is not installed")

SERIALS = [f"0815-000{k}" for k in range(5)]  # the emulator's cameras


@pytest.fixture
def served(tmp_path):
    """Opens an emulated camera serving one rendered board: (camera, image, board)."""
    from core.files import write_png
    from core.twin.render import Renderer
    from core.twin.rig import default_rig

    rig = default_rig()
    model = rig.cameras["main"].model
    board = rig.targets["ref"].target
    R = np.eye(3)
    t = np.array([-board.object_points()[:, 0].mean(), -board.object_points()[:, 1].mean(),
                  600.0])
    image = Renderer(model).render(board, R, t, blur_sigma_px=0.6, noise_std=1.0,
                                   rng=np.random.default_rng(1))
    opened = []

    def open_camera(serial=SERIALS[0], bits=8, **options):
        from devices.cameras.pylon import PylonCamera

        camera = PylonCamera(serial=serial, pixel_format=f"Mono{bits}",
                             roi=(0, 0, *model.image_size), **options)
        opened.append(camera)
        path = tmp_path / f"{serial}.png"
        write_png(path, image if bits == 8 else image.astype(np.uint16) * 257)
        camera.serve_image_file(path)
        return camera, image, board

    yield open_camera
    for camera in opened:
        camera.close()


def test_the_default_listing_asks_only_usb_and_the_emulator():
    """Listing cameras broadcasts on no network card unless asked: only the USB and the
    emulator's transport layers are asked, and the five emulated cameras are found."""
    from devices.cameras.pylon import LOCAL_CLASSES, find_pylon_cameras

    found = find_pylon_cameras()
    assert {c["device_class"] for c in found} <= set(LOCAL_CLASSES)
    emulated = [c for c in found if c["device_class"] == "BaslerCamEmu"]
    assert [c["serial"] for c in emulated] == SERIALS
    assert emulated[0]["label"] == "Basler Emulation (0815-0000)"
    assert emulated[0]["backend"] == "pylon" and "ip" not in emulated[0]


def test_software_trigger_one_frame_after_it_and_none_before(served):
    from core.acquisition.capture import MissedFrame

    camera, image, _ = served(timeout_s=0.3)
    with pytest.raises(MissedFrame, match="no frame within 0.3 s"):
        camera.collect()  # not triggered: nothing comes
    camera.trigger()
    grab = camera.collect()
    assert grab.image.dtype == np.uint8 and np.array_equal(grab.image, image)
    with pytest.raises(MissedFrame):
        camera.collect()  # one frame per trigger
    assert camera.grab().frame_counter == grab.frame_counter + 1


def test_a_failed_buffer_is_taken_again_then_reported(served):
    from core.acquisition.capture import take_shot
    from core.errors import DeviceError

    first, _, _ = served(SERIALS[0])
    second, _, _ = served(SERIALS[1])
    first._camera.ForceFailedBufferCount.Value = 1
    first._camera.ForceFailedBuffer.Execute()
    grabs = take_shot({"main": first, "aux1": second})  # the failed one triggered again
    assert set(grabs) == {"main", "aux1"}
    first._camera.ForceFailedBufferCount.Value = 2
    first._camera.ForceFailedBuffer.Execute()
    with pytest.raises(DeviceError) as raised:
        take_shot({"main": first, "aux1": second})
    assert str(raised.value) == ("pylon camera 0815-0000 (Emulation): no frame twice in a "
                                 "row: the frame came incomplete (it said: The buffer was "
                                 "incompletely grabbed.)")


def test_a_serial_no_camera_has_is_one_line():
    from core.errors import DeviceError
    from devices.cameras.pylon import PylonCamera

    with pytest.raises(DeviceError) as raised:
        PylonCamera(serial="21234567")
    message = str(raised.value)
    assert "\n" not in message and "21234567" in message and SERIALS[4] in message
    assert "network ones not looked for" in message


def test_twelve_bit_frames_are_kept_whole_and_detected(served, tmp_path):
    """Mono12 from the emulator fed a 16-bit file: saved as a 16-bit PNG, read back as it
    was, and the board found in it where it is in the 8-bit image."""
    import cv2

    from core.detection.points import detect_target
    from core.files import write_png

    camera, image, board = served(bits=12)
    grab = camera.grab()
    assert grab.image.dtype == np.uint16
    assert np.array_equal(grab.image >> 4, (image.astype(np.uint16) * 257) >> 4)
    path = tmp_path / "frame.png"
    write_png(path, grab.image)
    assert np.array_equal(cv2.imread(str(path), cv2.IMREAD_UNCHANGED), grab.image)
    found, _, _ = detect_target(grab.image, board)
    expected, _, _ = detect_target(image, board)
    assert np.abs(found - expected).max() < 0.05


def _sequence(folder, serials, shots):
    """A sequence file of `shots` on the twin's turntable, the emulated cameras of
    `serials` (name: serial) shown the twin."""
    from core.twin.rig import default_rig

    cameras = {name: {"backend": "pylon", "serial": serial, "twin_feed": True,
                      "pixel_format": "Mono8", "trigger": "software"}
               for name, serial in serials.items()}
    path = folder / "sequence.yaml"
    path.write_text(yaml.safe_dump({
        "rotvis_sequence": 1, "settle_s": 0.0,
        "turntable": {"driver": "sim", "port": "", "axes": {"pan": "pan", "tilt": "tilt"}},
        "targets": {name: default_rig().targets[name].target.to_spec()
                    for name in ("board", "ref")},  # as the twin has them
        "cameras": cameras, "shots": shots}, sort_keys=False))
    return path


def test_a_camera_closed_mid_sequence_stops_it_in_one_line_and_the_set_stays_valid(tmp_path):
    from core.acquisition.sequences import acquire_per_target, load_sequence
    from core.errors import DeviceError
    from core.formats.imageset import load_imageset
    from devices.controllers.sim import sim_turntable
    from devices.registry import SequenceCameras

    path = _sequence(tmp_path, {"aux1": SERIALS[1]}, [
        {"role": "axis-pan", "target": "board", "cameras": ["aux1"],
         "pan_deg": {"from": 0, "to": 40, "step": 10}}])
    sequence = load_sequence(path)
    turntable = sim_turntable("twin")
    cameras = SequenceCameras(sequence.cameras, turntable, sequence.turntable["axes"])
    job = acquire_per_target(sequence, tmp_path / "set", turntable, cameras)
    next(job)
    next(job)
    next(job)  # two shots taken
    cameras("aux1", "board").pylon.close()  # unplugged
    with pytest.raises(DeviceError) as raised:
        next(job)
    assert "\n" not in str(raised.value) and str(raised.value).startswith("pylon camera 0815")
    cameras.close()
    taken = load_imageset(tmp_path / "set")
    assert [f.shot for f in taken.frames] == [0, 1]
    assert all(f.frame_counter is not None for f in taken.frames)
    cameras = SequenceCameras(sequence.cameras, turntable, sequence.turntable["axes"])
    try:  # plugged in again: the same sequence takes the shots the set lacks
        for _ in acquire_per_target(sequence, tmp_path / "set", turntable, cameras):
            pass
    finally:
        cameras.close()
    assert [f.shot for f in load_imageset(tmp_path / "set").frames] == [0, 1, 2, 3, 4]


def test_the_simulated_rig_through_five_emulated_cameras_calibrates_to_the_truth(tmp_path):
    """`rotvis acquire` of seed 001's procedure (its angles thinned) through the real pylon
    API, each emulated Basler camera shown the twin at the turntable's reading, then
    `rotvis batch` on what it recorded: the axes where the twin has them, within their
    sigma."""
    from app.cli.main import main
    from core.geometry.kinematics import Axis
    from core.procedures.axes import direction_error_deg, position_error_mm
    from core.twin.rig import default_rig

    aux = ["aux1", "aux2", "aux3", "aux4"]
    serials = dict(zip(["main", *aux], SERIALS, strict=True))
    path = _sequence(tmp_path, serials, [
        {"role": "rig", "target": "board", "cameras": aux,
         "pan_deg": {"from": -180, "to": 135, "step": 45}, "tilt_deg": {"from": -10, "to": 10,
                                                                        "step": 20}},
        {"role": "register", "target": "ref", "cameras": ["main", "aux1"]},
        {"role": "axis-pan", "target": "board", "cameras": aux,
         "pan_deg": {"from": -180, "to": 150, "step": 30}},
        {"role": "axis-tilt", "target": "board", "cameras": aux,
         "tilt_deg": {"from": -40, "to": 40, "step": 20}}])
    folder = tmp_path / "set"
    assert main(["acquire", str(path), "-o", str(folder), "-q"]) == 0
    manifest = yaml.safe_load((folder / "imageset.yaml").read_text())
    assert manifest["simulated"]  # the emulator showed the twin
    # the camera's own count of frames (the emulator's starts again with every image it
    # is handed) and clock, beside every frame
    assert all("frame_counter" in f and "camera_timestamp_ns" in f for f in manifest["frames"])

    rig = default_rig()
    intrinsics = tmp_path / "intrinsics.yaml"
    intrinsics.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        name: {"image_size": list(rig.cameras[name].model.image_size),
               "camera_matrix": rig.cameras[name].model.camera_matrix.tolist(),
               "dist_coeffs": rig.cameras[name].model.dist_coeffs.tolist()}
        for name in serials}}))
    out = tmp_path / "calibration.yaml"
    assert main(["batch", str(folder), "-o", str(out), "--calib", str(intrinsics), "-q"]) == 0
    table = yaml.safe_load(out.read_text())["turntable"]
    for name in ("pan", "tilt"):
        found = Axis(table[name]["direction"], table[name]["point"])
        real = getattr(rig.turntable, name)
        assert direction_error_deg(found, real) < 3 * table[name]["direction_std_deg"]
        assert position_error_mm(found, real) < 3 * table[name]["point_std_mm"]


def test_rotvis_device_cameras_lists_both_backends_without_the_network(capsys):
    import json
    import os

    from app.cli.main import main

    genicam = pytest.importorskip("genicam", reason="the genicam extra is not installed")
    viky = os.path.join(os.path.dirname(genicam.__file__), "viky.cti")
    assert main(["device", "cameras", "--json", "--producer", viky]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert [c["serial"] for c in listed["cameras"] if c["backend"] == "pylon"] == SERIALS
    assert [c["serial"] for c in listed["cameras"] if c["backend"] == "genicam"] == ["0", "1",
                                                                                     "2"]
    assert all(c.get("device_class") != "BaslerGigE" for c in listed["cameras"])
    assert main(["device", "cameras", "--producer", str(viky) + ".missing"]) == 0
    printed = capsys.readouterr().out
    assert "genicam: not looked for: no GenTL producer at" in printed
    assert "GigE cameras not looked for" in printed
