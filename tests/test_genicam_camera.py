"""The genicam camera backend (harvesters over a GenTL producer) on the producer the
genicam wheel ships: viky.cti, three emulated devices (serials 0, 1, 2), 400 x 400
RGBa8 or Mono8, without ExposureTime, Gain or any trigger feature. No network."""

from __future__ import annotations

import logging
import os

import cv2
import numpy as np
import pytest
import yaml

pytest.importorskip("harvesters.core", reason="the genicam extra (harvesters) is not "
                    "installed: pip install -e '.[genicam]'")
genicam = pytest.importorskip("genicam", reason="the genicam extra (EMVA's genicam, which "
                              "ships the viky producer) is not installed")

from core.acquisition.capture import MissedFrame, take_shot  # noqa: E402
from core.acquisition.hardware import hardware_from_document  # noqa: E402
from core.errors import DeviceError, InputError  # noqa: E402
from core.formats.imageset import load_imageset  # noqa: E402
from devices.cameras.genicam import (  # noqa: E402
    GenicamCamera,
    find_genicam_cameras,
    grey_image,
)
from devices.registry import open_camera  # noqa: E402

VIKY = os.path.join(os.path.dirname(genicam.__file__), "viky.cti")
if not os.path.isfile(VIKY):
    pytest.skip("this genicam wheel ships no viky.cti (the producer of emulated devices)",
                allow_module_level=True)


@pytest.fixture(autouse=True)
def no_producer_path(monkeypatch):
    """The tests see no producer of this machine's, only the ones they name."""
    monkeypatch.delenv("GENICAM_GENTL64_PATH", raising=False)


@pytest.fixture
def camera():
    opened = []

    def open_(*args, **options):
        opened.append(GenicamCamera(*args, **options))
        return opened[-1]

    yield open_
    for one in opened:
        one.close()


def test_discovery_lists_the_producers_devices():
    found = find_genicam_cameras(VIKY)
    assert [c["serial"] for c in found] == ["0", "1", "2"]
    assert {c["backend"] for c in found} == {"genicam"}
    assert {c["producer"] for c in found} == {VIKY}
    assert {c["model"] for c in found} == {"Viky"}
    assert found[0]["label"] == f"{found[0]['vendor']} Viky (0)"


def test_the_producer_path_of_the_environment_finds_the_producer(monkeypatch, tmp_path, camera):
    monkeypatch.setenv("GENICAM_GENTL64_PATH",
                       os.pathsep.join([str(tmp_path), os.path.dirname(VIKY)]))
    assert [c["serial"] for c in find_genicam_cameras()] == ["0", "1", "2"]
    assert camera(None, serial="2").name == "genicam camera 2 (Viky)"


def test_without_any_producer_one_sentence(monkeypatch, tmp_path):
    monkeypatch.setenv("GENICAM_GENTL64_PATH", str(tmp_path))  # a folder without a .cti
    for attempt in (find_genicam_cameras, GenicamCamera):
        with pytest.raises(DeviceError) as error:
            attempt()
        assert "name the producer's .cti" in str(error.value)
        assert "GENICAM_GENTL64_PATH" in str(error.value)
        assert "\n" not in str(error.value)
    with pytest.raises(DeviceError, match="no GenTL producer at /no/such.cti"):
        find_genicam_cameras("/no/such.cti")


def test_open_by_serial_and_by_index_read_the_format_and_size(camera):
    by_serial = camera(VIKY, serial="1")
    by_index = camera(VIKY, index=2)  # the same producer, shared: both open at once
    assert by_serial.name == "genicam camera 1 (Viky)" and by_serial.serial == "1"
    assert by_index.serial == "2"
    assert by_serial._nodes.PixelFormat.value == "RGBa8"
    assert by_serial.image_size() == (400, 400)
    assert (by_serial._nodes.Width.value, by_serial._nodes.Height.value) == (400, 400)
    assert by_serial.warnings == [] and not hasattr(by_serial, "trigger")  # free run


def test_a_serial_that_no_device_has_is_one_line_naming_it():
    with pytest.raises(DeviceError) as error:
        GenicamCamera(VIKY, serial="40012345")
    message = str(error.value)
    assert "40012345" in message and "0, 1, 2" in message and "\n" not in message
    with pytest.raises(DeviceError, match="no device 7: the producer has 3"):
        GenicamCamera(VIKY, index=7)
    assert len(find_genicam_cameras(VIKY)) == 3  # nothing left open by the failures


def test_grab_a_grey_image_with_a_frame_counter_that_increases(camera):
    colour = camera(VIKY, serial="0")
    grabs = [colour.grab() for _ in range(3)]
    for grab in grabs:
        assert grab.image.shape == (400, 400) and grab.image.dtype == np.uint8
    counters = [g.frame_counter for g in grabs]
    assert all(isinstance(c, int) for c in counters)
    assert counters == sorted(set(counters))  # strictly increasing
    assert grabs[0].timestamp_s <= grabs[-1].timestamp_s
    assert grabs[0].camera_timestamp_ns is None  # viky has no timestamps: none, not 0
    mono = camera(VIKY, serial="1", pixel_format="Mono8")
    assert mono._nodes.PixelFormat.value == "Mono8" and mono.warnings == []
    grab = mono.grab()
    assert grab.image.shape == (400, 400) and grab.image.dtype == np.uint8
    assert take_shot({"a": colour, "b": mono}).keys() == {"a", "b"}


def test_what_the_device_lacks_is_a_warning_naming_the_feature(camera, caplog):
    with caplog.at_level(logging.WARNING, logger="rotvis.devices"):
        lacking = camera(VIKY, serial="0", exposure_us=5000, gain_db=3.0, trigger="software",
                         pixel_format="Mono12")
    named = {"ExposureTime": None, "Gain": None, "TriggerMode": None, "Mono12": None}
    for feature in named:
        named[feature] = [w for w in lacking.warnings if feature in w]
        assert len(named[feature]) == 1, (feature, lacking.warnings)
    assert len(lacking.warnings) == 4  # one sentence each
    assert all(w.startswith("genicam camera 0 (Viky): ") for w in lacking.warnings)
    assert [r.getMessage() for r in caplog.records] == lacking.warnings
    assert "RGBa8, Mono8" in named["Mono12"][0]  # what it has instead
    # without its trigger features the camera runs free, and has no trigger to call
    assert not hasattr(lacking, "trigger") and lacking.trigger_mode == "free-run"
    assert lacking.grab().image.shape == (400, 400)
    line = camera(VIKY, serial="1", trigger="line2")
    assert [w for w in line.warnings if "TriggerMode" in w]
    with pytest.raises(DeviceError, match="it has no ExposureTime it lets be set"):
        lacking.set_exposure_ms(10.0)
    with pytest.raises(DeviceError, match="it has no Gain it lets be set"):
        lacking.set_gain(1.0)


def test_no_frame_within_the_timeout_is_a_missed_frame(camera):
    stalled = camera(VIKY, serial="2", timeout_s=0.3)
    stalled._acquirer.stop()  # the device's stream stopped: no frame comes
    with pytest.raises(MissedFrame, match=r"no frame within 0.3 s"):
        stalled.grab()


def test_the_pixel_formats_read_as_grey():
    rng = np.random.default_rng(1)
    twelve = rng.integers(0, 4096, (4, 6), dtype=np.uint16)
    assert np.array_equal(grey_image(twelve.ravel(), 4, 6, "Mono12", "c"), twelve << 4)
    assert grey_image(twelve.ravel(), 4, 6, "Mono16", "c").dtype == np.uint16
    rgb = rng.integers(0, 256, (4, 6, 3), dtype=np.uint8)
    assert np.array_equal(grey_image(rgb.ravel(), 4, 6, "RGB8", "c"),
                          cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
    bayer = rng.integers(0, 256, (4, 6), dtype=np.uint8)
    grey = grey_image(bayer.ravel(), 4, 6, "BayerRG8", "c")
    assert grey.shape == (4, 6) and grey.dtype == np.uint8
    with pytest.raises(DeviceError, match="its pixel format YCbCr422_8 is not one rotvis"):
        grey_image(bayer.ravel(), 4, 6, "YCbCr422_8", "c")


def test_open_through_the_registry_and_the_hardware_configuration(camera):
    spec = {"backend": "genicam", "producer": VIKY, "serial": 1, "pixel_format": "Mono8",
            "trigger": "free-run", "timeout_s": 1.5}
    opened = open_camera("main", spec)
    try:
        assert opened.name == "genicam camera 1 (Viky)" and opened.timeout_s == 1.5
        assert opened.grab().image.shape == (400, 400)
    finally:
        opened.close()
    doc = {"rotvis_hardware": 1, "turntable": {"driver": "sim", "axes": {"pan": "pan"}},
           "cameras": {"main": spec}}
    assert hardware_from_document(doc).cameras["main"]["serial"] == "1"
    for bad, message in (({"exposure_us": -5}, "exposure_us: must be a finite number above 0"),
                         ({"trigger": "line9"}, "trigger must be one of free-run, software"),
                         ({"index": 0}, "by its serial or by its index, not both"),
                         ({"exposure": 5}, "a genicam camera has no exposure")):
        with pytest.raises(InputError, match=message):
            hardware_from_document({**doc, "cameras": {"main": {**spec, **bad}}})
        with pytest.raises(InputError, match=message):
            open_camera("main", {**spec, **bad})


def test_rotvis_acquire_with_a_genicam_camera(tmp_path, capsys):
    from app.cli.main import main

    sequence = tmp_path / "sequence.yaml"
    sequence.write_text(yaml.safe_dump({
        "rotvis_sequence": 1,
        "turntable": {"driver": "sim", "axes": {"pan": "pan", "tilt": "tilt"}},
        "settle_s": 0.0,
        "targets": {"wall": {"type": "chessboard", "grid": [11, 8], "spacing_mm": 15}},
        "cameras": {"main": {"backend": "genicam", "producer": VIKY, "serial": "0",
                             "exposure_us": 8000}},
        "shots": [{"role": "offset", "target": "wall", "cameras": ["main"],
                   "pan_deg": {"from": -2, "to": 2, "step": 2}}]}))
    out = tmp_path / "set"
    assert main(["acquire", str(sequence), "-o", str(out), "-q"]) == 0
    assert "it has no ExposureTime" in capsys.readouterr().err  # said, not ignored
    frames = load_imageset(out).frames
    assert [f.pan_deg for f in frames] == pytest.approx([-2, 0, 2])
    counters = [f.frame_counter for f in frames]
    assert all(isinstance(c, int) for c in counters) and counters == sorted(set(counters))
    written = yaml.safe_load((out / "imageset.yaml").read_text())["frames"]
    assert [f["frame_counter"] for f in written] == counters  # in the manifest's file
    for frame in frames:
        image = cv2.imread(str(out / frame.image), cv2.IMREAD_UNCHANGED)
        assert image.shape == (400, 400) and image.dtype == np.uint8


def test_without_the_extra_one_sentence_naming_it(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "harvesters.core", None)  # as if not installed
    for attempt in (lambda: GenicamCamera(VIKY), lambda: find_genicam_cameras(VIKY),
                    lambda: open_camera("main", {"backend": "genicam", "producer": VIKY})):
        with pytest.raises(InputError, match=r"the genicam backend needs the extra: "
                           r"pip install 'rotvis\[genicam\]'"):
            attempt()
