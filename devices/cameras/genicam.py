"""Any vendor's GenICam camera (`core.acquisition.capture.Camera`) through its GenTL
producer (the vendor's `.cti`), with harvesters (the `genicam` extra): the producer
named, or every `.cti` in the folders of GENICAM_GENTL64_PATH.

Features are set by their SFNC names (PixelFormat, ExposureTime in µs, Gain in dB,
TriggerSelector, TriggerMode, TriggerSource, TriggerSoftware). A feature the device
lacks, or will not let be written, is a warning (logged, and kept in the camera's
`warnings`), never silently ignored; a value it refuses is a DeviceError.

Triggers: "free-run" (TriggerMode Off: every grab drops the frames already waiting and
takes the next one), "software" (the camera has `trigger()`, which drops the frames
waiting and executes TriggerSoftware; `take_shot` triggers every such camera before it
collects any frame) or "line1" to "line4" (TriggerSource Line1 to Line4: each grab takes
the next frame the line triggered, so the line must pulse at the shots only). Only a
camera triggered by software has `trigger`: a camera asked for a software trigger that
lacks the features runs free, and says so.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from pathlib import Path

import numpy as np

from core.acquisition.capture import Grab, MissedFrame
from core.acquisition.hardware import TRIGGERS
from core.errors import DeviceError, InputError
from core.messages import say

LOG = logging.getLogger("rotvis.devices")

PRODUCER_PATH = "GENICAM_GENTL64_PATH"
BACKEND = "genicam"


def _harvester_class(where: str):
    try:
        from harvesters.core import Harvester
    except ImportError:
        raise InputError(say("the genicam backend needs the extra: pip install "
                             "'rotvis[genicam]'"), where) from None
    return Harvester


def producer_files(producer: str | None = None) -> list[str]:
    """The GenTL producers to load: `producer` (a .cti file), or every .cti in the
    folders of GENICAM_GENTL64_PATH; DeviceError when there is none."""
    if producer:
        if not Path(producer).is_file():
            raise DeviceError(BACKEND, say("no GenTL producer at {path} (name the "
                                           "producer's .cti file)", path=producer))
        return [str(producer)]
    found = []
    for folder in os.environ.get(PRODUCER_PATH, "").split(os.pathsep):
        if folder.strip() and Path(folder).is_dir():
            found += sorted(str(p) for p in Path(folder).glob("*.cti") if p.is_file())
    if not found:
        raise DeviceError(BACKEND, say("no GenTL producer: name the producer's .cti "
                                       "(producer) or set GENICAM_GENTL64_PATH to its "
                                       "folder"))
    return found


def _load(paths: list[str], where: str):
    """A new Harvester with `paths` loaded and its device list updated."""
    harvester = _harvester_class(where)()
    try:
        for path in paths:
            harvester.add_file(path, check_validity=True)
        harvester.update()
    except Exception as error:  # the producer's own exceptions (genicam.gentl)
        harvester.reset()
        raise DeviceError(where, say("the GenTL producer {paths} cannot be loaded",
                                     paths=", ".join(paths)), str(error)) from error
    return harvester


# A producer loaded a second time in one process offers no device: every camera (and
# every search) of one set of producers shares one Harvester, reset when the last
# camera closes. {producer paths: [Harvester, cameras open]}
_HARVESTERS: dict[tuple[str, ...], list] = {}
_HARVESTERS_LOCK = threading.Lock()


def _acquire_harvester(paths: list[str], where: str):
    key = tuple(paths)
    with _HARVESTERS_LOCK:
        if key not in _HARVESTERS:
            _HARVESTERS[key] = [_load(paths, where), 0]
        entry = _HARVESTERS[key]
        entry[1] += 1
        return entry[0]


def _release_harvester(harvester) -> None:
    with _HARVESTERS_LOCK:
        for key, entry in list(_HARVESTERS.items()):
            if entry[0] is harvester:
                entry[1] -= 1
                if entry[1] <= 0:
                    del _HARVESTERS[key]
                    harvester.reset()
                return


def _info(device, key: str) -> str:
    """A device information's `key` ("serial_number", "model", "vendor"), "" where the
    producer has none."""
    try:
        value = getattr(device, key, None)
    except Exception:  # a producer without that information raises
        return ""
    return "" if value is None else str(value)


def find_genicam_cameras(producer: str | None = None) -> list[dict]:
    """Every device the producer (or those on GENICAM_GENTL64_PATH) offers, as the
    hardware dialog lists them: {backend, producer, serial, model, vendor, label};
    InputError naming the extra without it (before any producer is looked for)."""
    _harvester_class(BACKEND)
    cameras = []
    for path in producer_files(producer):
        harvester = _acquire_harvester([path], BACKEND)
        try:
            for device in harvester.device_info_list:
                serial, model, vendor = (_info(device, k)
                                         for k in ("serial_number", "model", "vendor"))
                cameras.append({"backend": BACKEND, "producer": path, "serial": serial,
                                "model": model, "vendor": vendor,
                                "label": f"{vendor} {model} ({serial})"})
        finally:
            _release_harvester(harvester)
    return cameras


class GenicamCamera:
    """One device of a GenTL producer (`producer`, or those on GENICAM_GENTL64_PATH),
    chosen by `serial` (its serial number) or `index` (its place in the producers'
    device list; the first when neither is given), with its PixelFormat, ExposureTime
    (µs), Gain (dB) and trigger (one of TRIGGERS) set; `timeout_s` the wait for a frame.
    `warnings`: a sentence for every feature asked for that the device lacks."""

    def __init__(self, producer: str | None = None, serial: str | None = None,
                 index: int | None = None, pixel_format: str | None = None,
                 exposure_us: float | None = None, gain_db: float | None = None,
                 trigger: str = "free-run", timeout_s: float = 2.0):
        if trigger not in TRIGGERS:
            raise InputError(say("trigger must be one of {triggers}, not {trigger!r}",
                                 triggers=", ".join(TRIGGERS), trigger=trigger))
        self.name = f"genicam camera {serial if serial is not None else index or 0}"
        self.warnings: list[str] = []
        self.timeout_s = float(timeout_s)
        self.trigger_mode = "free-run"
        self._acquirer = None
        self._harvester = _acquire_harvester(producer_files(producer), self.name)
        try:
            self._open(serial, index)
            self._configure(pixel_format, exposure_us, gain_db, trigger)
            self._acquirer.start()
        except BaseException:
            self.close()
            raise

    # opening and setting up

    def _open(self, serial: str | None, index: int | None) -> None:
        devices = list(self._harvester.device_info_list)
        serials = [_info(d, "serial_number") for d in devices]
        offered = ", ".join(serials) or say("none")
        if serial is not None:
            if str(serial) not in serials:
                raise DeviceError(self.name, say("no device has the serial number {serial} "
                                                 "(the producer has: {serials})",
                                                 serial=serial, serials=offered))
            key = serials.index(str(serial))
        else:
            key = 0 if index is None else int(index)
            if not 0 <= key < len(devices):
                raise DeviceError(self.name, say("no device {index}: the producer has {count} "
                                                 "(serial numbers: {serials})", index=key,
                                                 count=len(devices), serials=offered))
        self.serial = serials[key]
        self.model = _info(devices[key], "model")
        self.vendor = _info(devices[key], "vendor")
        self.name = f"genicam camera {self.serial} ({self.model})"
        try:
            self._acquirer = self._harvester.create(key)
        except Exception as error:  # in use by another program, gone, ...
            raise DeviceError(self.name, say("cannot open it (another program may have it)"),
                              str(error)) from error
        self._nodes = self._acquirer.remote_device.node_map

    def _warn(self, sentence: str) -> None:
        LOG.warning("%s", sentence)
        self.warnings.append(sentence)

    def _node(self, feature: str, consequence: str | None = None, write: bool = True):
        """The node of `feature`, or None when the device lacks it (or cannot write it,
        when `write`): then, with a `consequence`, a warning naming it."""
        from genicam import genapi

        try:
            node = getattr(self._nodes, feature) if self._nodes.has_node(feature) else None
            implemented = node is not None and genapi.is_implemented(node)
            usable = implemented and (genapi.is_writable(node) if write
                                      else genapi.is_readable(node))
        except Exception:  # a node the producer cannot describe
            implemented = usable = False
        if usable:
            return node
        if consequence is not None:
            self._warn(say("{camera}: it has no {feature}: {consequence}", camera=self.name,
                           feature=feature, consequence=consequence) if not implemented else
                       say("{camera}: its {feature} cannot be written: {consequence}",
                           camera=self.name, feature=feature, consequence=consequence))
        return None

    def _write(self, node, feature: str, value) -> None:
        try:
            node.value = value
        except Exception as error:  # the device refuses the value
            raise DeviceError(self.name, say("it refused {feature} {value}", feature=feature,
                                             value=value), str(error)) from error

    def _choose(self, feature: str, entry: str, consequence: str | None) -> bool:
        """Set the enumeration `feature` to `entry`; False (a warning, with a
        `consequence`) when the device lacks the feature or that entry."""
        node = self._node(feature, consequence)
        if node is None:
            return False
        entries = list(node.symbolics)
        if entry not in entries:
            if consequence is not None:
                self._warn(say("{camera}: its {feature} has no {entry} (it has {entries}): "
                               "{consequence}", camera=self.name, feature=feature,
                               entry=entry, entries=", ".join(entries),
                               consequence=consequence))
            return False
        self._write(node, feature, entry)
        return True

    def _configure(self, pixel_format, exposure_us, gain_db, trigger) -> None:
        self._choose("AcquisitionMode", "Continuous", None)
        if pixel_format:
            self._choose("PixelFormat", str(pixel_format),
                         say("the pixel format stays {current}",
                             current=self._current("PixelFormat")))
        if exposure_us is not None:
            self._choose("ExposureAuto", "Off", None)
            node = self._node("ExposureTime", say("the exposure stays as the camera has it"))
            if node is not None:
                self._write(node, "ExposureTime", float(exposure_us))
        if gain_db is not None:
            self._choose("GainAuto", "Off", None)
            node = self._node("Gain", say("the gain stays as the camera has it"))
            if node is not None:
                self._write(node, "Gain", float(gain_db))
        self._set_trigger(trigger)

    def _current(self, feature: str) -> str:
        node = self._node(feature, write=False)
        return str(node.value) if node is not None else "?"

    def _set_trigger(self, trigger: str) -> None:
        free = say("it runs free (each grab takes its next frame)")
        if trigger == "free-run":  # a camera without TriggerMode runs free as asked
            self._choose("TriggerSelector", "FrameStart", None)
            self._choose("TriggerMode", "Off", None)
            return
        source = "Software" if trigger == "software" else f"Line{trigger[-1]}"
        self._choose("TriggerSelector", "FrameStart", None)  # a camera of one trigger lacks it
        if not self._choose("TriggerMode", "On", free):
            return
        if not self._choose("TriggerSource", source, free):
            self._choose("TriggerMode", "Off", None)
            return
        if trigger == "software":
            command = self._node("TriggerSoftware", free)
            if command is None:
                self._choose("TriggerMode", "Off", None)
                return
            self._command = command
            self.trigger = self._trigger_software  # take_shot triggers what has trigger()
        self.trigger_mode = trigger

    # the Camera protocol

    def image_size(self) -> tuple[int, int]:
        return (int(self._nodes.Width.value), int(self._nodes.Height.value))

    def _drop_waiting(self) -> None:
        """Queue again every frame already waiting (taken before this shot)."""
        while (buffer := self._acquirer.try_fetch(timeout=0.001)) is not None:
            buffer.queue()

    def _trigger_software(self) -> None:
        self._drop_waiting()
        try:
            self._command.execute()
        except Exception as error:
            raise DeviceError(self.name, say("the software trigger failed"),
                              str(error)) from error

    def grab(self) -> Grab:
        """A frame taken now: triggered by software where the camera is (`trigger`), the
        next one otherwise (free run: the frames already waiting dropped first; a line:
        the line's next)."""
        if self.trigger_mode == "software":
            self.trigger()
        elif self.trigger_mode == "free-run":
            self._drop_waiting()
        return self.collect()

    def collect(self) -> Grab:
        """The next frame to come (`take_shot` calls it after `trigger`); MissedFrame when
        none comes within the timeout or it comes incomplete."""
        incomplete = []
        events = self._acquirer.Events.INCOMPLETE_BUFFER
        self._acquirer.add_callback(events, _Count(incomplete))
        try:
            deadline = time.monotonic() + self.timeout_s
            while (left := deadline - time.monotonic()) > 0:
                buffer = self._acquirer.try_fetch(timeout=left)
                if buffer is not None:
                    with buffer:
                        return self._grab_of(buffer)
                if incomplete:  # harvesters queued the broken buffer again
                    raise MissedFrame(self.name, say("the frame came incomplete"))
        finally:
            self._acquirer.remove_callback(events)
        raise MissedFrame(self.name, say("no frame within {timeout_s:g} s",
                                         timeout_s=self.timeout_s))

    def _grab_of(self, buffer) -> Grab:
        component = buffer.payload.components[0]
        image = grey_image(component.data, int(component.height), int(component.width),
                           str(component.data_format), self.name)
        return Grab(image, time.time(), camera_timestamp_ns=_timestamp_ns(buffer),
                    frame_counter=_frame_counter(buffer))

    def _set_feature(self, feature: str, value: float) -> None:
        node = self._node(feature)
        if node is None:
            raise DeviceError(self.name, say("it has no {feature} it lets be set",
                                             feature=feature))
        self._write(node, feature, value)

    def set_exposure_ms(self, value: float) -> None:
        self._choose("ExposureAuto", "Off", None)
        self._set_feature("ExposureTime", float(value) * 1000.0)

    def set_gain(self, value: float) -> None:
        self._choose("GainAuto", "Off", None)
        self._set_feature("Gain", float(value))

    def close(self) -> None:
        """Stop and destroy the image acquirer (the device is free again), and let the
        producers go when no other camera of theirs is open. Again: nothing."""
        acquirer, harvester = self._acquirer, self._harvester
        self._acquirer = self._harvester = None
        try:
            if acquirer is not None:
                try:
                    acquirer.stop()
                finally:
                    acquirer.destroy()
        finally:
            if harvester is not None:
                _release_harvester(harvester)


def _timestamp_ns(buffer) -> int | None:
    """The camera's timestamp of the frame in ns (its ticks converted where the producer
    counts in other ticks), None where it has none (harvesters then says 0)."""
    try:
        ticks = int(buffer.timestamp or 0)  # ns when the producer has timestamp_ns
        if ticks <= 0:
            return None
        frequency = int(buffer.timestamp_frequency or 0)  # Hz
    except Exception:  # the producer cannot say
        return None
    if frequency <= 0:
        return None
    return ticks if frequency == 1_000_000_000 else ticks * 1_000_000_000 // frequency


def _frame_counter(buffer) -> int | None:
    try:
        return int(buffer.module.frame_id)
    except Exception:  # a producer without frame ids
        return None


class _Count:
    """A harvesters callback that notes each event in `seen`."""

    def __init__(self, seen: list):
        self.seen = seen

    def emit(self, context=None) -> None:
        self.seen.append(context)


_COLOUR = {"RGB8": ("COLOR_RGB2GRAY", 3), "BGR8": ("COLOR_BGR2GRAY", 3),
           "RGBa8": ("COLOR_RGBA2GRAY", 4), "BGRa8": ("COLOR_BGRA2GRAY", 4)}
_BAYER = {"RG": "COLOR_BayerRGGB2GRAY", "GR": "COLOR_BayerGRBG2GRAY",
          "GB": "COLOR_BayerGBRG2GRAY", "BG": "COLOR_BayerBGGR2GRAY"}


def grey_image(data: np.ndarray, height: int, width: int, pixel_format: str,
               camera: str) -> np.ndarray:
    """A copy of a frame's pixels (`data` as harvesters gives them, of `pixel_format`) as
    a greyscale (height, width) image: Mono8 and 8-bit colour uint8; 10 to 16 bits
    uint16, scaled to the whole 16-bit range (shifted left, lossless)."""
    import cv2

    data = np.asarray(data)
    if pixel_format in _COLOUR:
        code, channels = _COLOUR[pixel_format]
        return cv2.cvtColor(data.reshape(height, width, channels), getattr(cv2, code))
    bits = _bits(pixel_format)
    if bits is not None and (pixel_format.startswith("Mono")
                             or pixel_format[5:7] in _BAYER and pixel_format[:5] == "Bayer"):
        plane = data.reshape(height, width)
        if bits > 8:
            plane = plane.astype(np.uint16) << np.uint16(16 - bits)
        else:
            plane = plane.astype(np.uint8)
        if pixel_format.startswith("Bayer"):
            return cv2.cvtColor(plane, getattr(cv2, _BAYER[pixel_format[5:7]]))
        return plane.copy()
    raise DeviceError(camera, say("its pixel format {format} is not one rotvis reads "
                                  "(Mono8 to Mono16, RGB8, BGR8, RGBa8, BGRa8, Bayer 8 to 16 "
                                  "bits)", format=pixel_format))


def _bits(pixel_format: str) -> int | None:
    """The bits a pixel of Mono<n> or Bayer<xy><n> (n 8 to 16), else None."""
    digits = pixel_format[4:] if pixel_format.startswith("Mono") else pixel_format[7:]
    return int(digits) if digits.isdigit() and 8 <= int(digits) <= 16 else None
