"""The calibration chain at a glance, in the main window: each step in the operator's order
with its state (not done, done, stale, simulated) from the calibration's sections
(`core.reporting.chain`), what it needs, and the wizard that takes it; "Next" opens the
wizard of the first step the chain still needs."""

from __future__ import annotations

from app.gui.i18n import translated
from app.gui.qt import QtCore, QtGui, QtWidgets
from core.reporting.chain import DONE, NOT_DONE, SIMULATED, STALE, calibration_chain, next_step

STATE_COLOURS = {NOT_DONE: "#777777", DONE: "#206020", STALE: "#b00000", SIMULATED: "#a04000"}


translate = QtCore.QCoreApplication.translate


def step_title(step) -> str:
    """The step's name in the window's language."""
    if step.key == "intrinsics":
        return translate("ChainView", "Intrinsics of {camera}").format(camera=step.camera)
    return {
        "rig": translate("ChainView", "Auxiliary cameras' rig"),
        "registration": translate("ChainView", "Main camera's registration"),
        "axes": translate("ChainView", "Pan and tilt axes"),
        "offset": translate("ChainView", "Optical centre to pan axis"),
        "alignment": translate("ChainView", "Alignment on the pan axis (optional)"),
        "localization": translate("ChainView", "Positions"),
    }[step.key]


def step_needs(step) -> str:
    """What the step needs from the earlier ones, and what it changes."""
    return {
        "intrinsics": translate("ChainView", "Needs: a chessboard shown to the camera in "
                                "15 to 20 poses, or a saved image set."),
        "rig": translate("ChainView", "Needs: the auxiliary cameras' intrinsics. Taken "
                         "with the axes."),
        "registration": translate("ChainView", "Needs: the rig and the main camera's "
                                  "intrinsics. Taken with the axes."),
        "axes": translate("ChainView", "Needs: the intrinsics of every camera. The rig, "
                          "the registration and the axes are taken together."),
        "offset": translate("ChainView", "Needs: the main camera's intrinsics."),
        "alignment": translate("ChainView", "Needs: the offset. Moving the camera makes "
                               "the registration, the axes and the offset stale: take the "
                               "axes again afterwards."),
        "localization": translate("ChainView", "Needs: the intrinsics and the axes, "
                                  "neither stale."),
    }[step.key]


def state_text(step) -> str:
    return {NOT_DONE: translate("ChainView", "not done"),
            DONE: translate("ChainView", "done"),
            STALE: translate("ChainView", "stale"),
            SIMULATED: translate("ChainView", "done (simulated)")}[step.state]


def wizard_title(wizard: str) -> str:
    return {"intrinsics": translate("ChainView", "Camera intrinsics"),
            "axes": translate("ChainView", "Auxiliary cameras and axes"),
            "offset": translate("ChainView", "Optical centre to pan axis"),
            "localize": translate("ChainView", "Omnidirectional localization")}[wizard]


WIZARDS = ("intrinsics", "axes", "offset", "localize")  # in the operator's order


class ChainView(QtWidgets.QGroupBox):
    """The chain's steps in a table (double-click: the step's wizard), the next step and
    a button that opens its wizard. `window`: the main window, whose `open_<wizard>`
    methods open them."""

    def __init__(self, window):
        super().__init__(translate("ChainView", "Calibration, step by step"))
        self.window = window
        self.table = QtWidgets.QTableWidget(0, 2)
        self.table.setHorizontalHeaderLabels([translate("ChainView", "Step"),
                                              translate("ChainView", "State")])
        self.table.horizontalHeader().setSectionResizeMode(0, QtWidgets.QHeaderView.Stretch)
        self.table.horizontalHeader().setSectionResizeMode(
            1, QtWidgets.QHeaderView.ResizeToContents)
        self.table.verticalHeader().setVisible(False)
        self.table.verticalHeader().setDefaultSectionSize(
            self.table.fontMetrics().height() + 8)
        self.table.setEditTriggers(QtWidgets.QAbstractItemView.NoEditTriggers)
        self.table.setSelectionBehavior(QtWidgets.QAbstractItemView.SelectRows)
        self.table.cellDoubleClicked.connect(lambda row, _column: self.open(self.steps[row]))
        self.next_label = QtWidgets.QLabel()
        self.next_label.setWordWrap(True)
        self.next_button = QtWidgets.QPushButton()
        self.next_button.clicked.connect(lambda: self.open(self.next))
        layout = QtWidgets.QVBoxLayout(self)
        layout.addWidget(self.table, 1)
        layout.addWidget(self.next_label)
        layout.addWidget(self.next_button, 0, QtCore.Qt.AlignLeft)
        self.steps, self.next = [], None

    def show_chain(self, calibration, cameras: list[str], broken: bool = False) -> None:
        """The steps of `calibration` on a rig of `cameras`; `broken`: the file does not
        read (every step shows as not done, and the next step says so)."""
        self.steps = calibration_chain(calibration, cameras)
        self.table.setRowCount(len(self.steps))
        rows_height = len(self.steps) * self.table.verticalHeader().defaultSectionSize()
        self.table.setMinimumHeight(rows_height + self.table.horizontalHeader().height() + 6)
        for row, step in enumerate(self.steps):
            title = QtWidgets.QTableWidgetItem(step_title(step))
            state = QtWidgets.QTableWidgetItem(state_text(step))
            state.setForeground(QtGui.QColor(STATE_COLOURS[step.state]))
            tip = step_needs(step)
            if step.state == STALE:
                tip += "\n" + translate("ChainView", "Stale since {since}: {because}").format(
                    since=step.since or "?", because=translated(step.because))
            for item in (title, state):
                item.setToolTip(tip)
            self.table.setItem(row, 0, title)
            self.table.setItem(row, 1, state)
        self.next = None if broken else next_step(self.steps)
        if broken:
            self.next_label.setText(translate("ChainView", "calibration.yaml does not "
                                              "read: see the results."))
        elif self.next is None:
            self.next_label.setText(translate("ChainView", "Every step is done: the rig is "
                                              "calibrated."))
        else:
            title = step_title(self.next)
            if self.next.state == STALE:  # mid-sentence: "take main camera's registration"
                said = translate("ChainView", "Next: take {step} again ({because}).").format(
                    step=title[:1].lower() + title[1:], because=translated(self.next.because))
            else:
                said = translate("ChainView", "Next: {step}.").format(step=title)
            self.next_label.setText(said)
        self.next_button.setVisible(self.next is not None)
        if self.next is not None:
            self.next_button.setText(translate("ChainView", "Open {wizard}…").format(
                wizard=wizard_title(self.next.wizard)))
        self._fit_next_label()

    def resizeEvent(self, event: QtGui.QResizeEvent) -> None:
        super().resizeEvent(event)
        self._fit_next_label()

    def _fit_next_label(self) -> None:
        """The next step's label as tall as its wrapped lines at its width: the splitter
        around the chain keeps to the box's minimum height, which a wrapped label's
        own minimum leaves one line short (its second line was drawn over the table's
        last row)."""
        label = self.next_label
        label.setMinimumHeight(label.heightForWidth(label.width()))

    def open(self, step):
        """The wizard that takes `step`, on the step's camera where it is of one (the
        intrinsics of aux1: the intrinsics wizard with aux1 chosen)."""
        return None if step is None else self._open_wizard(step.wizard, step.camera)

    def _open_wizard(self, wizard: str, camera: str | None = None):
        opening = getattr(self.window, f"open_{wizard}")
        return opening() if camera is None else opening(camera=camera)
