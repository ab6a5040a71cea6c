"""The hardware configuration dialog: which driver and port turn the turntable (and
the controller's names of pan and tilt), the stage under the main camera, and each
camera's backend; or the simulated rig. It edits a `core.acquisition.hardware.HardwareConfig`
and checks it with `core.acquisition.hardware.hardware_from_document`; connecting is the main
window's (off the UI thread).

The cameras this computer sees are listed as the dialog opens, found off the UI thread
(pylon's USB and emulated cameras, `devices.cameras.pylon.find_pylon_cameras`; the
devices of the GenTL producers on GENICAM_GENTL64_PATH,
`devices.cameras.genicam.find_genicam_cameras`): each role's camera list offers them,
and a camera selected in the list can be given to a role. Network (GigE) cameras are
looked for only when the operator presses "Look for network cameras" (a broadcast out
of every network card). "Show a frame" grabs one frame of the selected camera, off the
UI thread.
"""

from __future__ import annotations

import contextlib
import threading

import numpy as np

from app.gui.i18n import error_sentence
from app.gui.qt import QtCore, QtGui, QtWidgets
from core.acquisition.hardware import (
    PIXEL_FORMATS,
    TRIGGERS,
    HardwareConfig,
    check_camera,
    hardware_from_document,
    simulated_hardware,
)
from core.errors import InputError, RotvisError

CAMERAS = ("main", "aux1", "aux2", "aux3", "aux4")
NOT_USED = "—"
OPTIONS = ("pixel_format", "exposure_us", "gain_db", "trigger")  # edited for pylon, genicam
FOUND_ONLY = ("label", "model", "vendor", "device_class")  # what a found camera's entry says
FRAME_SIDE = 320  # px, the longer side of the frame shown


def identity(entry: dict) -> tuple:
    """What names one device: its backend, producer and serial (or name, IP, index)."""
    return (entry.get("backend"), entry.get("producer"),
            next((str(entry[k]) for k in ("serial", "user_name", "ip", "index")
                  if entry.get(k) is not None), None))


def found_entry(found: dict) -> dict:
    """The configuration entry of a camera the search found (a network camera by its IP
    address: opening it then needs no broadcast)."""
    entry = {k: v for k, v in found.items() if k not in FOUND_ONLY}
    if found.get("device_class") == "BaslerGigE" and entry.get("ip"):
        entry.pop("serial", None)
    return entry


def frame_pixmap(image: np.ndarray, side: int = FRAME_SIDE) -> QtGui.QPixmap:
    """A grey or BGR frame as a pixmap, its longer side `side` px: a frame of 10 to 16
    bits in 8, as every view shows it (`core.detection.depth.display_copy`)."""
    from core.detection.depth import display_copy

    shown = np.ascontiguousarray(display_copy(image))
    height, width = shown.shape[:2]
    if shown.ndim == 3:
        shown = np.ascontiguousarray(shown[..., 2::-1][..., :3])  # BGR(A) -> RGB
        picture = QtGui.QImage(shown.data, width, height, 3 * width,
                               QtGui.QImage.Format_RGB888)
    else:
        picture = QtGui.QImage(shown.data, width, height, width,
                               QtGui.QImage.Format_Grayscale8)
    return QtGui.QPixmap.fromImage(picture.copy()).scaled(
        side, side, QtCore.Qt.KeepAspectRatio, QtCore.Qt.SmoothTransformation)


def emitted(signal, *args) -> None:
    """Emit `signal` from a worker thread; nothing when its dialog is gone meanwhile."""
    with contextlib.suppress(RuntimeError):  # the dialog's C++ object was deleted
        signal.emit(*args)


def find_local_cameras() -> tuple[list[dict], list[str]]:
    """The USB and emulated cameras of both backends, and a sentence for each backend
    that could not look (its extra not installed, no GenTL producer): slow (a second),
    for a thread of its own."""
    from devices.cameras.genicam import find_genicam_cameras
    from devices.cameras.pylon import find_pylon_cameras

    found, unable = [], []
    for find in (find_pylon_cameras, find_genicam_cameras):
        try:
            found.extend(find())
        except RotvisError as exc:
            unable.append(error_sentence(exc))
    return found, unable


def find_network_cameras() -> tuple[list[dict], list[str]]:
    """The pylon cameras, GigE ones too (a broadcast out of every network card)."""
    from devices.cameras.pylon import find_pylon_cameras

    try:
        return find_pylon_cameras(network=True), []
    except RotvisError as exc:
        return [], [error_sentence(exc)]


def grab_one(name: str, entry: dict):
    """One frame of the camera of `entry` (checked), opened for it and closed again."""
    from devices.registry import open_camera

    spec = {k: v for k, v in entry.items() if k != "twin_feed"}  # the emulator's own image
    camera = open_camera(name, check_camera(spec, name))
    try:
        return camera.grab().image
    finally:
        camera.close()


def _port_box(current: str) -> QtWidgets.QComboBox:
    """An editable list of this machine's serial ports (any pyserial URL may be typed)."""
    from devices.transport.serial_line import serial_ports

    box = QtWidgets.QComboBox()
    box.setEditable(True)
    for device, description in serial_ports():
        box.addItem(device, description)
    box.setCurrentText(current)
    box.setMinimumWidth(220)
    return box


class HardwareDialog(QtWidgets.QDialog):
    found_signal = QtCore.Signal(object, object, bool)  # cameras, sentences, of the network
    frame_signal = QtCore.Signal(object, str)  # image or None, what to say of it
    searched = QtCore.Signal()  # a search for cameras ended (listed, or said why not)
    framed = QtCore.Signal()  # "Show a frame" ended (shown, or said why not)

    def __init__(self, config: HardwareConfig, parent=None):
        from devices.registry import DRIVERS

        super().__init__(parent)
        self.setWindowTitle(self.tr("Hardware"))
        self.config = config
        table, stage = config.turntable, config.stage

        self.driver = QtWidgets.QComboBox()
        self.driver.addItems([d for d in DRIVERS if d != "sim-stage"])
        self.driver.setCurrentText(table.driver)
        self.port = _port_box(table.port)
        self.pan = QtWidgets.QLineEdit(table.axes.get("pan", "1"))
        self.tilt = QtWidgets.QLineEdit(table.axes.get("tilt", ""))
        self.tilt.setPlaceholderText(self.tr("empty: a one-axis turntable"))
        turntable_box = QtWidgets.QGroupBox(self.tr("Turntable"))
        form = QtWidgets.QFormLayout(turntable_box)
        form.addRow(self.tr("Driver"), self.driver)
        form.addRow(self.tr("Port"), self.port)
        form.addRow(self.tr("Pan axis (controller's name)"), self.pan)
        form.addRow(self.tr("Tilt axis (controller's name)"), self.tilt)

        self.stage_box = QtWidgets.QGroupBox(self.tr("Motorized stage under the main camera"))
        self.stage_box.setCheckable(True)
        self.stage_box.setChecked(stage is not None)
        self.stage_driver = QtWidgets.QComboBox()
        self.stage_driver.addItems(list(DRIVERS))
        self.stage_driver.setCurrentText(stage.driver if stage else "sim-stage")
        self.stage_port = _port_box(stage.port if stage else "")
        self.stage_x = QtWidgets.QLineEdit(stage.axes.get("x", "") if stage else "x")
        self.stage_z = QtWidgets.QLineEdit(stage.axes.get("z", "") if stage else "z")
        form = QtWidgets.QFormLayout(self.stage_box)
        form.addRow(self.tr("Driver"), self.stage_driver)
        form.addRow(self.tr("Port"), self.stage_port)
        form.addRow(self.tr("Axis along the camera's x"), self.stage_x)
        form.addRow(self.tr("Axis along the camera's z (optical axis)"), self.stage_z)

        cameras_box = QtWidgets.QGroupBox(self.tr("Cameras"))
        grid = QtWidgets.QGridLayout(cameras_box)
        for column, heading in enumerate((
                self.tr("Camera"), self.tr("Source (device index, stream URL or video file)"),
                self.tr("Pixel format"), self.tr("Exposure (µs)"), self.tr("Gain (dB)"),
                self.tr("Trigger")), start=1):
            grid.addWidget(QtWidgets.QLabel(heading), 0, column)
        self.choices, self.sources = {}, {}
        self.pixel_formats, self.exposures, self.gains, self.triggers = {}, {}, {}, {}
        for row, name in enumerate(CAMERAS, start=1):
            spec = config.cameras.get(name)
            choice = QtWidgets.QComboBox()
            choice.addItem(self.tr("the digital twin's camera"), {"backend": "twin"})
            choice.addItem(self.tr("OpenCV (index, stream or file)"), {"backend": "opencv"})
            choice.addItem(NOT_USED, None)
            if spec is not None and spec["backend"] not in ("twin", "opencv"):
                kept = {k: v for k, v in spec.items() if k not in OPTIONS}
                choice.addItem(self.tr("{camera} (as configured)").format(
                    camera=self._configured_label(spec)), kept)
            choice.setCurrentIndex(self._index_of(choice, spec))
            source = QtWidgets.QLineEdit(str(spec.get("source", "")) if spec else "")
            pixel_format = QtWidgets.QComboBox()
            pixel_format.setEditable(True)  # a genicam device's own formats may be typed
            pixel_format.addItems(["", *PIXEL_FORMATS])
            pixel_format.setCurrentText(str(spec.get("pixel_format", "")) if spec else "")
            pixel_format.lineEdit().setPlaceholderText(self.tr("the camera's"))
            exposure, gain = QtWidgets.QLineEdit(), QtWidgets.QLineEdit()
            for box, key in ((exposure, "exposure_us"), (gain, "gain_db")):
                box.setText(f"{spec[key]:g}" if spec and isinstance(spec.get(key), int | float)
                            else str(spec.get(key, "")) if spec else "")
                box.setPlaceholderText(self.tr("the camera's"))
            trigger = QtWidgets.QComboBox()
            trigger.addItems(["", *TRIGGERS])
            trigger.setCurrentText(str(spec.get("trigger", "")) if spec else "")
            for widget in (pixel_format, exposure, gain, trigger):
                widget.setMinimumWidth(100)
            grid.addWidget(QtWidgets.QLabel(name), row, 0)
            for column, widget in enumerate((choice, source, pixel_format, exposure, gain,
                                             trigger), start=1):
                grid.addWidget(widget, row, column)
            self.choices[name], self.sources[name] = choice, source
            self.pixel_formats[name], self.exposures[name] = pixel_format, exposure
            self.gains[name], self.triggers[name] = gain, trigger
            choice.currentIndexChanged.connect(lambda _, name=name: self._enable(name))
            self._enable(name)

        found_box = QtWidgets.QGroupBox(self.tr("Cameras found"))
        self.found = QtWidgets.QListWidget()
        self.found.setMaximumHeight(140)
        self.found_status = QtWidgets.QLabel(self.tr("Looking for USB and emulated cameras…"))
        self.found_status.setWordWrap(True)
        self.network_button = QtWidgets.QPushButton(self.tr("Look for network cameras"))
        self.network_button.setToolTip(self.tr("Asks every network card for GigE cameras "
                                               "(a broadcast)"))
        self.network_button.clicked.connect(self.look_on_the_network)
        self.assign_role = QtWidgets.QComboBox()
        self.assign_role.addItems(list(CAMERAS))
        self.assign_button = QtWidgets.QPushButton(self.tr("Use as"))
        self.assign_button.clicked.connect(lambda: self.assign(self.assign_role.currentText()))
        self.frame_button = QtWidgets.QPushButton(self.tr("Show a frame"))
        self.frame_button.clicked.connect(self.show_frame)
        self.frame = QtWidgets.QLabel()
        self.frame.setAlignment(QtCore.Qt.AlignCenter)
        self.frame.setMinimumSize(FRAME_SIDE, FRAME_SIDE)
        self.frame_caption = QtWidgets.QLabel()
        self.frame_caption.setWordWrap(True)
        for button in (self.assign_button, self.frame_button):
            button.setEnabled(False)
        # pylon's emulated cameras send a test pattern of their own: shown the twin, they
        # are the simulated rig through the real pylon API (their images simulated)
        self.emulated_twin = QtWidgets.QCheckBox(self.tr(
            "Emulated Basler cameras show the digital twin at the turntable's reading"))
        self.emulated_twin.setChecked(not any(  # unless a pylon camera is set without it
            spec.get("backend") == "pylon" and not spec.get("twin_feed")
            for spec in config.cameras.values()))
        self.found.currentRowChanged.connect(self._found_selected)
        actions = QtWidgets.QHBoxLayout()
        for widget in (self.assign_button, self.assign_role, self.frame_button):
            actions.addWidget(widget)
        actions.addStretch(1)
        actions.addWidget(self.network_button)
        left = QtWidgets.QVBoxLayout()
        for widget in (self.found, self.found_status, self.emulated_twin):
            left.addWidget(widget)
        left.addLayout(actions)
        right = QtWidgets.QVBoxLayout()
        right.addWidget(self.frame, 1)
        right.addWidget(self.frame_caption)
        found_layout = QtWidgets.QHBoxLayout(found_box)
        found_layout.addLayout(left, 2)
        found_layout.addLayout(right, 1)
        self.found_cameras: list[dict] = []  # as found, each with its label
        self._emulated: set[tuple] = set()  # the identities of pylon's emulated cameras
        self._searches = 0  # searches under way
        self.found_signal.connect(self._found)
        self.frame_signal.connect(self._framed)
        self._search(find_local_cameras)

        self.error = QtWidgets.QLabel()
        self.error.setWordWrap(True)
        self.error.setStyleSheet("color: #b00000;")
        simulated = QtWidgets.QPushButton(self.tr("The simulated rig"))
        simulated.clicked.connect(self._simulated)
        buttons = QtWidgets.QDialogButtonBox(QtWidgets.QDialogButtonBox.Ok
                                             | QtWidgets.QDialogButtonBox.Cancel)
        buttons.addButton(simulated, QtWidgets.QDialogButtonBox.ResetRole)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        layout = QtWidgets.QVBoxLayout(self)
        for widget in (turntable_box, self.stage_box, cameras_box, found_box, self.error,
                       buttons):
            layout.addWidget(widget)

    # the cameras: each role's entry

    def _configured_label(self, spec: dict) -> str:
        which = identity(spec)[2] or ""
        return f"{spec['backend']} {which}".strip()

    @staticmethod
    def _index_of(choice: QtWidgets.QComboBox, spec: dict | None) -> int:
        """The item of `choice` that is `spec`'s camera (not used: the NOT_USED item)."""
        for index in range(choice.count()):
            data = choice.itemData(index)
            if spec is None and data is None:
                return index
            if spec is not None and data is not None and (
                    identity(data) == identity(spec) if spec["backend"] not in ("twin", "opencv")
                    else data["backend"] == spec["backend"]):
                return index
        return choice.findData(None)

    def _enable(self, name: str) -> None:
        """The source for an opencv camera, the options for a pylon or genicam one."""
        entry = self.choices[name].currentData()
        backend = entry["backend"] if entry else None
        self.sources[name].setEnabled(backend == "opencv")
        for box in (self.pixel_formats, self.exposures, self.gains, self.triggers):
            box[name].setEnabled(backend in ("pylon", "genicam"))

    def camera_entry(self, name: str) -> dict | None:
        """The role's camera entry as filled in (unchecked), None when not used."""
        entry = self.choices[name].currentData()
        if entry is None:
            return None
        entry = dict(entry)
        if entry["backend"] == "opencv":
            entry["source"] = self.sources[name].text().strip()
        if identity(entry) in self._emulated:
            entry.pop("twin_feed", None)
            if self.emulated_twin.isChecked():
                entry["twin_feed"] = True
        if entry["backend"] in ("pylon", "genicam"):
            for key, text in (("pixel_format", self.pixel_formats[name].currentText()),
                              ("exposure_us", self.exposures[name].text()),
                              ("gain_db", self.gains[name].text()),
                              ("trigger", self.triggers[name].currentText())):
                if text.strip():
                    entry[key] = text.strip()  # numbers checked by check_camera
        return entry

    def chosen(self) -> HardwareConfig:
        """The configuration as filled in; InputError for what does not hold together."""
        axes = {"pan": self.pan.text().strip()}
        if self.tilt.text().strip():
            axes["tilt"] = self.tilt.text().strip()
        cameras = {name: self.camera_entry(name) for name in CAMERAS}
        doc = {"rotvis_hardware": 1,
               "turntable": {"driver": self.driver.currentText(),
                             "port": self.port.currentText().strip(), "axes": axes},
               "cameras": {name: entry for name, entry in cameras.items() if entry}}
        if self.stage_box.isChecked():
            stage_axes = {k: box.text().strip() for k, box in (("x", self.stage_x),
                                                                ("z", self.stage_z))
                          if box.text().strip()}
            doc["stage"] = {"driver": self.stage_driver.currentText(),
                            "port": self.stage_port.currentText().strip(), "axes": stage_axes}
        return hardware_from_document(doc, self.tr("hardware"))

    # the cameras found

    def _search(self, find) -> None:
        """Run `find` (find_local_cameras or find_network_cameras) on a thread of its own;
        the list takes what it finds."""
        network = find is find_network_cameras
        self._searches += 1
        self.network_button.setEnabled(False)
        threading.Thread(target=lambda: emitted(self.found_signal, *find(), network),
                         name="rotvis-find-cameras", daemon=True).start()

    def look_on_the_network(self) -> None:
        """Look for GigE cameras too: a broadcast out of every network card (only when the
        operator asks)."""
        self.found_status.setText(self.tr("Looking for cameras on the network too…"))
        self._search(find_network_cameras)

    def _found(self, cameras: list, unable: list, network: bool) -> None:
        self._searches -= 1
        self.network_button.setEnabled(self._searches == 0)
        known = {identity(found_entry(c)) for c in self.found_cameras}
        for camera in cameras:
            entry = found_entry(camera)
            if identity(entry) in known:
                continue
            known.add(identity(entry))
            if camera.get("device_class") == "BaslerCamEmu":
                self._emulated.add(identity(entry))
            self.found_cameras.append(camera)
            item = QtWidgets.QListWidgetItem(camera["label"])
            item.setData(QtCore.Qt.UserRole, camera)
            self.found.addItem(item)
            for choice in self.choices.values():
                self._offer(choice, camera["label"], entry)
        lines = [self.tr("{count} cameras found{where}.").format(
            count=len(self.found_cameras),
            where=(self.tr(" (network ones too)") if network
                   else self.tr(" (USB and emulated; network ones not looked for)")))]
        self.found_status.setText(" ".join(lines + list(unable)))
        self.searched.emit()

    def _offer(self, choice: QtWidgets.QComboBox, label: str, entry: dict) -> None:
        """Put a found camera into a role's list: in place of the configured item that is
        the same device (keeping that entry's further keys), or after the others."""
        for index in range(choice.count()):
            data = choice.itemData(index)
            if data is not None and data["backend"] in ("pylon", "genicam") and (
                    identity(data) == identity(entry)):
                choice.setItemText(index, label)
                return
        choice.addItem(label, entry)

    def _found_selected(self, row: int) -> None:
        for button in (self.assign_button, self.frame_button):
            button.setEnabled(row >= 0)

    def selected_camera(self) -> dict | None:
        item = self.found.currentItem()
        return None if item is None else item.data(QtCore.Qt.UserRole)

    def assign(self, name: str) -> None:
        """The camera selected in the list becomes role `name`'s."""
        camera = self.selected_camera()
        if camera is None:
            return
        choice = self.choices[name]
        index = next(i for i in range(choice.count()) if choice.itemData(i) is not None
                     and identity(choice.itemData(i)) == identity(found_entry(camera)))
        choice.setCurrentIndex(index)

    def _role_of(self, camera: dict) -> str | None:
        """The role the found camera is given to in the dialog, if any."""
        for name, choice in self.choices.items():
            data = choice.currentData()
            if data is not None and identity(data) == identity(found_entry(camera)):
                return name
        return None

    def show_frame(self) -> None:
        """Grab one frame of the selected camera (with its role's settings as filled in,
        when it has one), off the UI thread."""
        camera = self.selected_camera()
        if camera is None:
            return
        role = self._role_of(camera)
        entry = self.camera_entry(role) if role else found_entry(camera)
        label = camera["label"]
        self.frame_button.setEnabled(False)
        self.frame_caption.setText(self.tr("Grabbing a frame of {camera}…").format(camera=label))

        def grab():
            try:
                image = grab_one(role or label, entry)
            except RotvisError as exc:
                emitted(self.frame_signal, None, error_sentence(exc))
                return
            except Exception as exc:  # a defect or the driver's own: one sentence
                emitted(self.frame_signal, None, f"{label}: {exc}")
                return
            emitted(self.frame_signal, image, label)

        threading.Thread(target=grab, name="rotvis-show-frame", daemon=True).start()

    def _framed(self, image, said: str) -> None:
        self.frame_button.setEnabled(self.found.currentRow() >= 0)
        if image is None:
            self.frame.clear()
            self.frame_caption.setText(said)
        else:
            self.frame.setPixmap(frame_pixmap(image, FRAME_SIDE - 16))
            height, width = image.shape[:2]
            bits = 16 if image.dtype == np.uint16 else 8
            self.frame_caption.setText(
                self.tr("{camera}: {width} × {height} px, {bits} bits{shown}").format(
                    camera=said, width=width, height=height, bits=bits,
                    shown=self.tr(" (shown as 8)") if bits > 8 else ""))
        self.framed.emit()

    def _simulated(self) -> None:
        self.config = simulated_hardware()
        super().accept()

    def accept(self) -> None:
        try:
            self.config = self.chosen()
        except InputError as exc:
            self.error.setText(error_sentence(exc))
            return
        super().accept()
