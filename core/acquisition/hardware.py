"""The rig's hardware configuration: which controller turns pan and tilt (its driver,
port and the controller's names of the two axes), the translation stage under the main
camera if there is one (its axes from the camera's own x, y, z), and the cameras (each
a backend: ``opencv`` with a device index, stream or file as ``source``, or ``twin``,
the digital twin's camera of that name).

The application keeps it between runs as a YAML document:

    rotvis_hardware: 1
    turntable: {driver: pi-gcs, port: /dev/ttyUSB0, axes: {pan: "1", tilt: "2"}}
    stage: {driver: grbl, port: /dev/ttyACM0, axes: {x: X, z: Z}}     # optional
    cameras: {main: {backend: opencv, source: "0"}}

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
CAMERA_BACKENDS = ("opencv", "twin", "genicam")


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
                and all(c["backend"] == "twin" for c in self.cameras.values()))

    def takes_simulated(self, cameras) -> bool:
        """Whether images taken by `cameras` (names) on this rig are simulated: a twin's
        camera takes them, or the twin's turntable turned them (`images_simulated`)."""
        return images_simulated(self.turntable.driver,
                                [self.cameras.get(name, {}).get("backend", "")
                                 for name in cameras])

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


def images_simulated(turntable_driver: str, camera_backends) -> bool:
    """The one rule for marking an image set simulated, in every front end: the twin's
    turntable turned the cameras (its readings are the twin's, not a controller's), or a
    twin's camera took an image."""
    return turntable_driver == "sim" or any(b == "twin" for b in camera_backends)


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
    checked = {}
    for name, spec in cameras.items():
        place = f"{where}: cameras.{name}"
        if not isinstance(spec, dict) or spec.get("backend") not in CAMERA_BACKENDS:
            raise InputError(say("backend must be one of {backends}",
                                 backends=", ".join(CAMERA_BACKENDS)), place)
        if spec["backend"] == "opencv" and not str(spec.get("source", "")).strip():
            raise InputError(say("an opencv camera needs a source (device index, stream URL "
                                 "or video file)"), place)
        if spec["backend"] == "genicam":
            spec = {"backend": "genicam", **genicam_options(spec, place)}
        checked[str(name)] = {k: str(v) if k == "source" else v for k, v in spec.items()}
    return HardwareConfig(turntable, checked, stage)


GENICAM_TRIGGERS = ("free-run", "software", "line1", "line2", "line3", "line4")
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
    if trigger not in GENICAM_TRIGGERS:
        raise InputError(say("trigger must be one of {triggers}, not {trigger!r}",
                             triggers=", ".join(GENICAM_TRIGGERS), trigger=trigger), where)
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
