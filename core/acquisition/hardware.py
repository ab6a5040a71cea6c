"""The rig's hardware configuration: which controller turns pan and tilt (its driver,
port and the controller's names of the two axes), the translation stage under the main
camera if there is one (its axes from the camera's own x, y, z), and the cameras (each
a backend: ``opencv`` with a device index, stream or file as ``source``; ``pylon``, a
Basler camera by ``serial``, ``user_name`` or ``ip``, with ``pixel_format``,
``exposure_us``, ``gain_db``, ``roi`` [x, y, width, height], ``trigger`` (TRIGGERS) and
``timeout_s``; or ``twin``, the digital twin's camera of that name). A pylon camera with
``twin_feed: true`` is pylon's camera emulator shown the twin's renders (its images are
simulated).

The application keeps it between runs as a YAML document:

    rotvis_hardware: 1
    turntable: {driver: pi-gcs, port: /dev/ttyUSB0, axes: {pan: "1", tilt: "2"}}
    stage: {driver: grbl, port: /dev/ttyACM0, axes: {x: X, z: Z}}     # optional
    cameras:
      main: {backend: pylon, serial: "40012345", pixel_format: Mono12, exposure_us: 8000,
             gain_db: 0, trigger: software}
      aux1: {backend: opencv, source: "0"}

`simulated_hardware()` is the digital twin's, used when nothing is configured; the
drivers themselves are opened by `devices.rig_devices.connect`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from core.errors import InputError
from core.files import check_schema
from core.messages import say
from core.numbers import checked_number

SCHEMA_VERSION = 1
CAMERA_BACKENDS = ("opencv", "twin", "pylon", "genicam")
PIXEL_FORMATS = {"Mono8": 8, "Mono10": 10, "Mono12": 12, "Mono16": 16}  # and their bits
TRIGGERS = ("free-run", "software", "line1", "line2", "line3", "line4")


@dataclass(frozen=True)
class ControllerEntry:
    """One motion controller: driver name (`devices.registry.DRIVERS`), port (a serial
    device, a pyserial URL, or empty for the simulated ones) and the map from rotvis's
    axis names (pan, tilt; or the camera's x, y, z for a stage) to the controller's."""

    driver: str
    port: str
    axes: dict[str, str]

    def to_spec(self) -> dict:
        return {"driver": self.driver, "port": self.port, "axes": dict(self.axes)}


@dataclass(frozen=True)
class HardwareConfig:
    turntable: ControllerEntry
    cameras: dict[str, dict] = field(default_factory=dict)  # name: {backend, source}
    stage: ControllerEntry | None = None

    @property
    def simulated(self) -> bool:
        """Whether nothing of it is real hardware (every result then says simulated)."""
        return (self.turntable.driver == "sim"
                and (self.stage is None or self.stage.driver == "sim-stage")
                and all(camera_simulated(c) for c in self.cameras.values()))

    def takes_simulated(self, cameras) -> bool:
        """Whether images taken by `cameras` (names) on this rig are simulated: a twin's
        camera takes them, or the twin's turntable turned them (`images_simulated`)."""
        return images_simulated(self.turntable.driver,
                                [self.cameras.get(name, {}) for name in cameras])

    def describe(self) -> str:
        """One line for the main window: what is connected where."""
        def controller(entry: ControllerEntry) -> str:
            axes = ", ".join(f"{ours} {theirs}" for ours, theirs in entry.axes.items())
            return f"{entry.driver}{' on ' + entry.port if entry.port else ''} ({axes})"

        cameras = ", ".join(f"{name} ({spec['backend']}"
                            f"{' ' + str(spec['source']) if 'source' in spec else ''})"
                            for name, spec in self.cameras.items())
        parts = [f"turntable {controller(self.turntable)}"]
        if self.stage is not None:
            parts.append(f"stage {controller(self.stage)}")
        parts.append(f"cameras {cameras}")
        return "; ".join(parts)

    def to_document(self) -> dict:
        doc = {"rotvis_hardware": SCHEMA_VERSION, "turntable": self.turntable.to_spec(),
               "cameras": {name: dict(spec) for name, spec in self.cameras.items()}}
        if self.stage is not None:
            doc["stage"] = self.stage.to_spec()
        return doc


def camera_simulated(spec: dict) -> bool:
    """Whether a camera entry's images are the twin's: its own camera, or pylon's
    emulator shown the twin's renders."""
    return spec.get("backend") == "twin" or bool(spec.get("twin_feed"))


def images_simulated(turntable_driver: str, camera_specs) -> bool:
    """The one rule for marking an image set simulated, in every front end: the twin's
    turntable turned the cameras (its readings are the twin's, not a controller's), or a
    camera of the twin's (`camera_simulated`, of the entries `camera_specs`) took an
    image."""
    return turntable_driver == "sim" or any(camera_simulated(c) for c in camera_specs)


def check_camera(spec: object, where: str, backends: tuple[str, ...] = CAMERA_BACKENDS) -> dict:
    """A camera entry of the configuration (or, with its `backends`, of a sequence file),
    checked: its backend and the settings that backend takes; InputError at `where`
    naming the first mistake."""
    if not isinstance(spec, dict) or spec.get("backend") not in backends:
        raise InputError(say("backend must be one of {backends}",
                             backends=", ".join(backends)), where)
    if spec["backend"] == "opencv" and not str(spec.get("source", "")).strip():
        raise InputError(say("an opencv camera needs a source (device index, stream URL "
                             "or video file)"), where)
    checked = {k: str(v) if k in ("source", "serial", "user_name", "ip") else v
               for k, v in spec.items()}
    if spec["backend"] == "pylon":
        _check_pylon(checked, where)
    if spec["backend"] == "genicam":
        checked = {"backend": "genicam", **genicam_options(spec, where)}
    return checked


def _check_pylon(spec: dict, where: str) -> None:
    if not any(spec.get(key) for key in ("serial", "user_name", "ip")):
        raise InputError(say("a pylon camera needs its serial, user_name or ip"), where)
    if spec.get("pixel_format") not in (None, *PIXEL_FORMATS):
        raise InputError(say("pixel_format must be one of {formats}",
                             formats=", ".join(PIXEL_FORMATS)), where)
    trigger = spec.get("trigger", "software")
    if trigger not in TRIGGERS:
        raise InputError(say("trigger must be one of {triggers}, not {trigger!r}",
                             triggers=", ".join(TRIGGERS), trigger=trigger), where)
    for key, bounds in (("exposure_us", {"above": 0.0}), ("gain_db", {}),
                        ("timeout_s", {"above": 0.0, "high": 3600.0})):
        if key in spec:
            spec[key] = checked_number(spec[key], f"{where}.{key}", **bounds)
    roi = spec.get("roi")
    if roi is not None:
        if not isinstance(roi, list | tuple) or len(roi) != 4:
            raise InputError(say("roi is [x, y, width, height] in pixels"), f"{where}.roi")
        spec["roi"] = [checked_number(v, f"{where}.roi", low=0, whole=True) for v in roi]
    for key in ("network", "twin_feed"):
        if not isinstance(spec.get(key, False), bool):
            raise InputError(say("{key} is true or false", key=key), f"{where}.{key}")


def simulated_hardware() -> HardwareConfig:
    """The digital twin: its turntable, its stage under the main camera, its cameras."""
    return HardwareConfig(
        ControllerEntry("sim", "", {"pan": "pan", "tilt": "tilt"}),
        {name: {"backend": "twin"} for name in ("main", "aux1", "aux2", "aux3", "aux4")},
        ControllerEntry("sim-stage", "", {"x": "x", "z": "z"}))


def hardware_from_document(doc: object, where: str = "hardware") -> HardwareConfig:
    """Read and check a configuration; InputError naming the place of any mistake."""
    doc = check_schema(doc, "rotvis_hardware", SCHEMA_VERSION, where,
                       say("hardware configuration"))
    turntable = _controller(doc.get("turntable"), ("pan", "tilt"), f"{where}: turntable")
    if "pan" not in turntable.axes:
        raise InputError(say("axes: name the controller's pan axis (and tilt, if it has one)"),
                         f"{where}: turntable")
    stage = (None if doc.get("stage") is None
             else _controller(doc["stage"], ("x", "y", "z"), f"{where}: stage"))
    cameras = doc.get("cameras")
    if not isinstance(cameras, dict) or not cameras:
        raise InputError(say("cameras: name at least one camera and its backend"), where)
    checked = {str(name): check_camera(spec, f"{where}: cameras.{name}")
               for name, spec in cameras.items()}
    return HardwareConfig(turntable, checked, stage)


GENICAM_KEYS = ("producer", "serial", "index", "pixel_format", "exposure_us", "gain_db",
                "trigger", "timeout_s")
MOST_TIMEOUT_S = 3600.0


def genicam_options(spec: dict, where: str) -> dict:
    """A genicam camera's entry (backend genicam; producer: its .cti, serial or index,
    pixel_format, exposure_us, gain_db, trigger, timeout_s; each optional) checked, as
    the options of `devices.cameras.genicam.GenicamCamera`; InputError at `where`."""
    unknown = sorted(str(k) for k in spec if k != "backend" and k not in GENICAM_KEYS)
    if unknown:
        raise InputError(say("a genicam camera has no {keys} (it takes {known})",
                             keys=", ".join(unknown), known=", ".join(GENICAM_KEYS)), where)
    options = {}
    for key in ("producer", "serial", "pixel_format"):
        if spec.get(key) is not None:
            if not str(spec[key]).strip():
                raise InputError(say("{key} must not be empty", key=key), where)
            options[key] = str(spec[key]).strip()
    if spec.get("index") is not None:
        if "serial" in options:
            raise InputError(say("name the camera by its serial or by its index, not both"),
                             where)
        options["index"] = checked_number(spec["index"], f"{where}.index", 0, 1000,
                                          whole=True)
    if spec.get("exposure_us") is not None:
        options["exposure_us"] = checked_number(spec["exposure_us"], f"{where}.exposure_us",
                                                above=0.0)
    if spec.get("gain_db") is not None:
        options["gain_db"] = checked_number(spec["gain_db"], f"{where}.gain_db")
    trigger = spec.get("trigger", "free-run")
    if trigger not in TRIGGERS:
        raise InputError(say("trigger must be one of {triggers}, not {trigger!r}",
                             triggers=", ".join(TRIGGERS), trigger=trigger), where)
    options["trigger"] = trigger
    options["timeout_s"] = checked_number(spec.get("timeout_s", 2.0), f"{where}.timeout_s",
                                          above=0.0, high=MOST_TIMEOUT_S)
    return options


def _controller(spec: object, names: tuple[str, ...], where: str) -> ControllerEntry:
    if not isinstance(spec, dict) or not str(spec.get("driver", "")).strip():
        raise InputError(say("needs a driver, a port and its axes"), where)
    axes = spec.get("axes") or {}
    if not isinstance(axes, dict) or not axes or not set(axes) <= set(names):
        raise InputError(say("axes: map {axes} to the controller's axis names",
                             axes=", ".join(names)), where)
    return ControllerEntry(str(spec["driver"]), str(spec.get("port") or ""),
                           {str(k): str(v) for k, v in axes.items()})
