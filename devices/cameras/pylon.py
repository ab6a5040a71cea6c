"""Basler cameras through pylon (Basler's `pypylon`, the `basler` extra): USB3 Vision and
GigE Vision cameras, and pylon's camera emulator (device class ``BaslerCamEmu``, as
many as ``PYLON_CAMEMU`` says).

A camera is opened by its serial number, its user-defined name, or (GigE) its IP
address, and set up as the hardware configuration says: pixel format (Mono8, Mono10,
Mono12, Mono16), exposure time (µs), gain (dB), region of interest and trigger (free
run, software trigger, or a hardware line). Frames of more than 8 bits come as uint16
scaled to the whole 16-bit range (`core.acquisition.capture.Grab`).

Looking for cameras asks only the USB and emulator transport layers: enumerating GigE
cameras broadcasts out of every network card, so it happens only when asked
(`find_pylon_cameras(network=True)`, the hardware dialog's button), and a GigE camera
is otherwise opened by its IP address (no broadcast) or with ``network: true`` in its
entry.
"""

from __future__ import annotations

import time

import numpy as np

from core.acquisition.capture import Grab, MissedFrame
from core.acquisition.hardware import PIXEL_FORMATS, TRIGGERS
from core.errors import DeviceError, InputError
from core.messages import say

LOCAL_CLASSES = ("BaslerUsb", "BaslerCamEmu")  # transport layers that need no network
NETWORK_CLASSES = ("BaslerGigE",)


def _pylon():
    """pypylon's pylon and genicam modules; InputError naming the extra without them."""
    try:
        from pypylon import genicam, pylon
    except ImportError:
        raise InputError(say("the pylon backend needs Basler's pypylon: pip install "
                             "'rotvis[basler]'")) from None
    return pylon, genicam


def _first_line(exc: Exception) -> str:
    """What pylon said, without its file and line."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text.split(" : ")[0].strip()


def _devices(network: bool) -> list:
    """pylon's device infos of the transport layers asked (GigE only with `network`)."""
    pylon, _ = _pylon()
    factory = pylon.TlFactory.GetInstance()
    found = []
    for device_class in LOCAL_CLASSES + (NETWORK_CLASSES if network else ()):
        layer = factory.CreateTl(device_class)
        if layer is None:  # this pylon has no such transport layer
            continue
        try:
            found.extend(layer.EnumerateDevices())
        finally:
            factory.ReleaseTl(layer)
    return found


def find_pylon_cameras(network: bool = False) -> list[dict]:
    """The pylon cameras this computer sees, each as a hardware-configuration entry with
    a label: USB and emulated cameras; GigE cameras only with `network` (a broadcast)."""
    cameras = []
    for info in _devices(network):
        entry = {"backend": "pylon", "serial": info.GetSerialNumber()}
        if info.GetDeviceClass() == "BaslerGigE" and info.GetIpAddress():
            entry["ip"] = info.GetIpAddress()
        name = info.GetUserDefinedName()
        cameras.append({**entry, "model": info.GetModelName(), "device_class":
                        info.GetDeviceClass(), "label": f"Basler {info.GetModelName()} "
                        f"({info.GetSerialNumber()}{', ' + name if name else ''})"})
    return cameras


class PylonCamera:
    """One pylon camera, open and grabbing until `close()`.

    `serial`, `user_name` or `ip` say which camera (the first given); `network` lets a
    serial or name be looked for among GigE cameras too (a broadcast). `pixel_format`
    one of PIXEL_FORMATS (the camera's own when None), `exposure_us`, `gain_db`, `roi`
    (x, y, width, height px) as the camera is to take them, `trigger` one of TRIGGERS,
    `timeout_s` how long a frame may take to come."""

    def __init__(self, serial: str | None = None, user_name: str | None = None,
                 ip: str | None = None, network: bool = False,
                 pixel_format: str | None = None, exposure_us: float | None = None,
                 gain_db: float | None = None, roi: tuple[int, int, int, int] | None = None,
                 trigger: str = "software", timeout_s: float = 2.0):
        pylon, genicam = _pylon()
        self._pylon, self._genicam = pylon, genicam
        which = serial or user_name or ip
        if which is None:
            raise InputError(say("a pylon camera needs its serial, user_name or ip"))
        self.name = f"pylon camera {which}"
        if trigger not in TRIGGERS:
            raise InputError(say("trigger must be one of {triggers}, not {trigger!r}",
                                 triggers=", ".join(TRIGGERS), trigger=trigger), self.name)
        if pixel_format is not None and pixel_format not in PIXEL_FORMATS:
            raise InputError(say("pixel_format must be one of {formats}",
                                 formats=", ".join(PIXEL_FORMATS)), self.name)
        self.trigger_mode, self.timeout_s = trigger, timeout_s
        device = self._create(serial, user_name, ip, network)
        self._camera = pylon.InstantCamera(device)
        try:
            self._camera.Open()
            self.device_class = self._camera.GetDeviceInfo().GetDeviceClass()
            self.name = (f"pylon camera {self._camera.GetDeviceInfo().GetSerialNumber()} "
                         f"({self._camera.GetDeviceInfo().GetModelName()})")
            if roi is not None:
                self._set_roi(roi)
            if pixel_format is not None:
                self._set("PixelFormat", pixel_format)
            self.bits = PIXEL_FORMATS.get(self._camera.PixelFormat.Value, 8)
            self._ns_per_tick = self._tick_ns()
            if exposure_us is not None:
                self.set_exposure_us(exposure_us)
            if gain_db is not None:
                self.set_gain(gain_db)
            self._set_trigger()
            self._start()
        except genicam.GenericException as exc:
            self.close()
            raise DeviceError(self.name, say("pylon could not set it up"),
                              _first_line(exc)) from None

    def _create(self, serial, user_name, ip, network):
        """The pylon device of the camera asked for; DeviceError naming what was looked
        for and the serials seen when none is it."""
        pylon, genicam = self._pylon, self._genicam
        factory = pylon.TlFactory.GetInstance()
        if serial is None and user_name is None:  # by IP: a unicast to that address
            info = pylon.DeviceInfo()
            info.SetDeviceClass("BaslerGigE")
            info.SetIpAddress(ip)
            try:
                return factory.CreateDevice(info)
            except genicam.GenericException as exc:
                raise DeviceError(self.name, say("no camera answers at that address"),
                                  _first_line(exc)) from None
        seen = _devices(network)
        for info in seen:
            if (serial is not None and info.GetSerialNumber() == serial) or (
                    serial is None and info.GetUserDefinedName() == user_name):
                return factory.CreateDevice(info)
        where = (say("among the USB, network and emulated cameras") if network
                 else say("among the USB and emulated cameras (network ones not looked for)"))
        raise DeviceError(self.name, say("no such camera {where}; seen: {seen}", where=where,
                                         seen=", ".join(i.GetSerialNumber() for i in seen)
                                         or say("none")))

    def _tick_ns(self) -> float:
        """Nanoseconds per tick of the camera's clock: a GigE camera says its clock's
        frequency (GevTimestampTickFrequency, 125 MHz on many); a USB3 Vision camera's
        ticks are nanoseconds."""
        node = self._camera.GetNodeMap().GetNode("GevTimestampTickFrequency")
        if node is None or not self._genicam.IsReadable(node) or not node.GetValue():
            return 1.0
        return 1e9 / node.GetValue()

    def _node(self, feature: str):
        node = self._camera.GetNodeMap().GetNode(feature)
        if node is None or not self._genicam.IsWritable(node):
            raise DeviceError(self.name, say("it has no {feature} it lets be set", feature=feature))
        return node

    def _set(self, feature: str, value) -> None:
        node = self._node(feature)
        try:
            node.FromString(value) if isinstance(value, str) else node.SetValue(value)
        except self._genicam.GenericException as exc:
            raise DeviceError(self.name, say("it refused {feature} {value}", feature=feature,
                                             value=value), _first_line(exc)) from None

    def _set_roi(self, roi) -> None:
        x, y, width, height = (int(v) for v in roi)
        self._set("OffsetX", 0)
        self._set("OffsetY", 0)
        self._set("Width", width)
        self._set("Height", height)
        self._set("OffsetX", x)
        self._set("OffsetY", y)

    def _set_trigger(self) -> None:
        self._set("TriggerSelector", "FrameStart")
        if self.trigger_mode == "free-run":
            self._set("TriggerMode", "Off")
            return
        self._set("TriggerMode", "On")
        self._set("TriggerSource", "Software" if self.trigger_mode == "software"
                  else "Line" + self.trigger_mode[len("line"):])

    def _start(self) -> None:
        pylon = self._pylon
        self._camera.StartGrabbing(pylon.GrabStrategy_LatestImageOnly
                                   if self.trigger_mode == "free-run"
                                   else pylon.GrabStrategy_OneByOne)

    def serve_image_file(self, path: str) -> None:
        """pylon's camera emulator sends the image file `path` from now on (8- or 16-bit
        PNG or TIFF; pylon scales it to the pixel format); DeviceError for a real
        camera. The emulator reads the file when grabbing starts: grabbing restarts."""
        if self.device_class != "BaslerCamEmu":
            raise DeviceError(self.name, say("only pylon's camera emulator takes images from "
                                             "a file"))
        try:
            self._camera.StopGrabbing()
            self._set("TestImageSelector", "Off")
            self._set("ImageFileMode", "On")
            self._set("ImageFilename", str(path))
            self._start()
        except self._genicam.GenericException as exc:
            raise DeviceError(self.name, say("the emulator did not take the image file"),
                              _first_line(exc)) from None

    def image_size(self) -> tuple[int, int]:
        return int(self._camera.Width.Value), int(self._camera.Height.Value)

    def trigger(self) -> None:
        """Start one frame's exposure: a software trigger, once the camera is ready for
        one; for a hardware line, nothing (the line's edge starts it)."""
        if self.trigger_mode == "free-run" or self.trigger_mode.startswith("line"):
            return
        genicam = self._genicam
        try:
            if not self._camera.WaitForFrameTriggerReady(
                    int(self.timeout_s * 1000), self._pylon.TimeoutHandling_Return):
                raise MissedFrame(self.name, say("not ready for a trigger within {seconds:g} s",
                                                 seconds=self.timeout_s))
            self._camera.ExecuteSoftwareTrigger()
        except genicam.GenericException as exc:
            raise self._lost(exc) from None

    def grab(self) -> Grab:
        """A frame taken now: `trigger()`, then `collect()`."""
        self.trigger()
        return self.collect()

    def collect(self) -> Grab:
        """The frame of the last trigger (free run: the next frame), as `Grab`;
        MissedFrame when none comes within the timeout or it comes incomplete,
        DeviceError when the camera is gone."""
        pylon, genicam = self._pylon, self._genicam
        try:
            if self.trigger_mode == "free-run":  # a frame begun before this call is old
                stale = self._camera.RetrieveResult(0, pylon.TimeoutHandling_Return)
                if stale.IsValid():
                    stale.Release()
            result = self._camera.RetrieveResult(int(self.timeout_s * 1000),
                                                 pylon.TimeoutHandling_Return)
        except genicam.GenericException as exc:
            raise self._lost(exc) from None
        if not result.IsValid():
            if self._camera.IsCameraDeviceRemoved():
                raise DeviceError(self.name, say("the camera is gone (unplugged, or its "
                                                 "connection lost)"))
            raise MissedFrame(self.name, say("no frame within {timeout_s:g} s",
                                             timeout_s=self.timeout_s))
        try:
            if not result.GrabSucceeded():
                code = result.GetErrorCode()
                raise MissedFrame(self.name, say("the frame came incomplete"),
                                  result.GetErrorDescription() + (f" (0x{code:x})" if code
                                                                  else ""))
            image = np.array(result.Array)  # a copy: the buffer goes back to pylon
            stamp = round(result.GetTimeStamp() * self._ns_per_tick)
            counter = int(result.GetImageNumber())
        finally:
            result.Release()
        if image.dtype == np.uint16 and self.bits < 16:
            image <<= 16 - self.bits  # the camera's values over the whole 16-bit range
        return Grab(image, time.time(), camera_timestamp_ns=stamp, frame_counter=counter)

    def _lost(self, exc: Exception) -> DeviceError:
        if self._camera.IsCameraDeviceRemoved():
            return DeviceError(self.name, say("the camera is gone (unplugged, or its "
                                              "connection lost)"), _first_line(exc))
        return DeviceError(self.name, say("pylon failed"), _first_line(exc))

    def set_exposure_us(self, value: float) -> None:
        feature = ("ExposureTime" if self._camera.GetNodeMap().GetNode("ExposureTime")
                   is not None else "ExposureTimeAbs")  # older GigE cameras' name
        self._set(feature, float(value))

    def set_exposure_ms(self, value: float) -> None:
        self.set_exposure_us(1000.0 * value)

    def set_gain(self, value: float) -> None:
        """Gain in dB."""
        self._set("Gain", float(value))

    def close(self) -> None:
        """Stop grabbing and let the camera go (also half opened)."""
        camera = getattr(self, "_camera", None)
        if camera is None:
            return
        try:
            if camera.IsGrabbing():
                camera.StopGrabbing()
            if camera.IsOpen():
                camera.Close()
            camera.DestroyDevice()
        except self._genicam.GenericException:
            pass  # a camera that is gone is closed
