"""Small widgets the wizards share."""

from __future__ import annotations

from pathlib import Path

from app.gui.i18n import error_sentence, translated
from app.gui.qt import QtCore, QtGui, QtWidgets


def breakable_path(text: str) -> str:
    """`text` with a zero-width space after every path separator, so that a label that
    wraps its words can break a long path there instead of clipping it."""
    return text.replace("/", "/\u200b").replace("\\", "\\\u200b")


def chosen_path(text: str) -> Path:
    """A path the operator typed or chose, made absolute (from the folder rotvis was
    started in) so that every message naming a file under it names it in full."""
    return Path(text.strip()).expanduser().absolute()


def number_box(value: float, low: float, high: float, step: float,
               decimals: int = 1) -> QtWidgets.QDoubleSpinBox:
    """A spin box for a number in [low, high], starting at `value`."""
    box = QtWidgets.QDoubleSpinBox()
    box.setRange(low, high)
    box.setSingleStep(step)
    box.setDecimals(decimals)
    box.setValue(value)
    return box


def view_3d(frame: str, extent_mm: float = 3000.0, spacing_mm: float = 250.0,
            distance_mm: float = 4000.0):
    """A 3D view of the rig in camera `frame`'s frame (`app.gui.plots.RigView`: its items
    named, a legend) with that frame's axes and a grid of `extent_mm` in squares of
    `spacing_mm` (the scale, stated in the legend), seen from `distance_mm`; only where
    `qt.opengl_available()`."""
    from app.gui.plots import RigView

    view = RigView(distance_mm)
    view.add_grid(extent_mm, spacing_mm)
    view.add_frame(frame)
    return view


class TargetRow(QtWidgets.QWidget):
    """A target described in one row: its kind, grid (columns × rows of inner corners
    or dots) and spacing (mm); `target()` is the `core.geometry.targets.Target` it describes.
    Read-only (`show_target(..., editable=False)`) where the twin's own target is meant."""

    def __init__(self, target=None):
        super().__init__()
        self.kind = QtWidgets.QComboBox()
        self.kind.addItems(["chessboard", "circles", "acircles", "charuco"])
        self.cols, self.rows = QtWidgets.QSpinBox(), QtWidgets.QSpinBox()
        for box in (self.cols, self.rows):
            box.setRange(3, 60)
        self.spacing = number_box(25.0, 0.1, 500.0, 0.5, 3)
        row = QtWidgets.QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        for widget in (self.kind, self.cols, QtWidgets.QLabel("×"), self.rows,
                       QtWidgets.QLabel(self.tr("spacing (mm)")), self.spacing):
            row.addWidget(widget)
        row.addStretch(1)
        if target is not None:
            self.show_target(target)
        else:
            self.cols.setValue(11)
            self.rows.setValue(8)

    def show_target(self, target, editable: bool = True) -> None:
        self.kind.setCurrentText(target.kind)
        self.cols.setValue(target.grid[0])
        self.rows.setValue(target.grid[1])
        self.spacing.setValue(target.spacing_mm)
        for widget in (self.kind, self.cols, self.rows, self.spacing):
            widget.setEnabled(editable)

    def target(self, where: str = "target"):
        """The Target described; InputError (naming `where`) for one that cannot be."""
        from core.geometry.targets import Target

        return Target.from_spec({"type": self.kind.currentText(),
                                 "grid": [self.cols.value(), self.rows.value()],
                                 "spacing_mm": self.spacing.value()}, where)


def offer_export(wizard: QtWidgets.QWizard, project) -> None:
    """An "Export…" button on the wizard's last page, once the calibration file of the
    project folder `project` exists (the file in use: `core.project.CalibrationFile.
    in_use`): the export dialog for what the wizard wrote."""
    from app.gui.export_dialog import ExportDialog
    from core.project import Project

    def calibration_file():
        return Project(project).calibration_file.in_use().path

    wizard.setButtonText(QtWidgets.QWizard.CustomButton1,
                         QtCore.QCoreApplication.translate("Wizard", "Export…"))
    wizard.setOption(QtWidgets.QWizard.HaveCustomButton1, True)
    button = wizard.button(QtWidgets.QWizard.CustomButton1)
    button.setVisible(False)

    def follow(_page_id: int) -> None:
        page = wizard.currentPage()
        button.setVisible(page is not None and page.isFinalPage()
                          and calibration_file().exists())

    def export() -> None:
        wizard.export_dialog = ExportDialog(calibration_file(), wizard)
        wizard.export_dialog.show()

    wizard.currentIdChanged.connect(follow)
    button.clicked.connect(export)


WARNINGS_SHOWN = 4  # the first few on the page; all of them in the log


def fit_rows(table: QtWidgets.QTableWidget, most: int = 10) -> None:
    """`table` exactly as tall as its header and every row it has (its first `most` rows,
    the rest scrolled to): a layout that squeezes it (a plot beside it that stretches)
    would otherwise show some of its rows only (2 of 3 reference distances)."""
    rows = sum(table.rowHeight(r) for r in range(min(table.rowCount(), most)))
    table.setFixedHeight(table.horizontalHeader().sizeHint().height() + rows
                         + 2 * table.frameWidth())


def warnings_label() -> QtWidgets.QLabel:
    """Where a results page says what the step left out or could not read."""
    label = QtWidgets.QLabel()
    label.setWordWrap(True)
    label.setStyleSheet("color: #a04000;")
    label.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
    label.setVisible(False)  # until there is something to say
    return label


def show_warnings(label: QtWidgets.QLabel, warnings: list[str], log) -> None:
    """A step's warnings (`core.pipeline`'s, in its words: an image that does not read, a
    view rejected, a frame left out) on its page, the first few, and in the log, many of
    one kind summed up after a few (`core.messages.summarised`)."""
    from app.gui.i18n import translated
    from core.messages import summarised

    for warning in summarised(warnings):
        log(QtCore.QCoreApplication.translate("Warnings", "warning: {warning}").format(
            warning=translated(warning)))
    warnings = [translated(warning) for warning in warnings]
    lines = warnings[:WARNINGS_SHOWN]
    if len(warnings) > WARNINGS_SHOWN:
        lines.append(QtCore.QCoreApplication.translate(
            "Warnings", "… and {count} more, in the log.").format(
            count=len(warnings) - WARNINGS_SHOWN))
    label.setText("\n".join(lines))
    label.setVisible(bool(lines))


def ask_to_make_stale(parent: QtWidgets.QWidget, sections: list[str]) -> bool:
    """Whether to go on with a change that marks `sections` (their labels, core's
    sentences) stale in calibration.yaml: a question that names them, No by default;
    True at once, without a question, when there are none."""
    if not sections:
        return True
    translate = QtCore.QCoreApplication.translate
    names = "\n".join(f"\N{BULLET} {translated(section)}" for section in sections)
    answer = QtWidgets.QMessageBox.question(
        parent, translate("Results", "Results that will be stale"),
        translate("Results", "This marks stale in calibration.yaml:\n{sections}\n\nThey "
                  "will have to be taken again. Go on?").format(sections=names),
        QtWidgets.QMessageBox.Yes | QtWidgets.QMessageBox.No, QtWidgets.QMessageBox.No)
    return answer == QtWidgets.QMessageBox.Yes


def commit_results(wizard: QtWidgets.QWizard, project, sections, label: QtWidgets.QLabel,
                   what: str) -> None:
    """Write `sections` into the project's calibration (`core.project.Project.commit`),
    say where on `label` and in the log, once (what the user must know in its place, such
    as the results written beside a calibration.yaml that is not rotvis's), and tell the
    main window."""
    from core.errors import RotvisError

    translate = QtCore.QCoreApplication.translate
    step = translate("Results", RESULT_NAMES.get(what, what))
    try:
        written = project.commit(sections)
    except RotvisError as exc:  # a folder gone, a disk full: said, nothing half-written
        reason = error_sentence(exc)
        label.setText(translate("Results", "Not written: {reason}").format(reason=reason))
        wizard.log(translate("Results", "{step}: not written: {reason}").format(
            step=step, reason=reason))
        return
    if written.note:  # it names the file: said once
        label.setText(translated(written.note))
        wizard.log(f"{step}: {label.text()}")
    else:
        label.setText(translate("Results", "Written to {file}").format(file=written.path))
        wizard.log(translate("Results", "{step}: wrote {file}").format(step=step,
                                                                      file=written.path))
    wizard.written.emit(str(written.path))


# the results' names in the log, for the translation files
RESULT_NAMES = {"intrinsics": QtCore.QT_TRANSLATE_NOOP("Results", "intrinsics"),
                "axes": QtCore.QT_TRANSLATE_NOOP("Results", "axes"),
                "offset": QtCore.QT_TRANSLATE_NOOP("Results", "offset"),
                "localization": QtCore.QT_TRANSLATE_NOOP("Results", "localization")}


STEP_WIZARDS = {"intrinsics": QtCore.QT_TRANSLATE_NOOP("Wizards", "Camera intrinsics"),
                "rig": QtCore.QT_TRANSLATE_NOOP("Wizards", "Auxiliary cameras and axes"),
                "axes": QtCore.QT_TRANSLATE_NOOP("Wizards", "Auxiliary cameras and axes"),
                "offset": QtCore.QT_TRANSLATE_NOOP("Wizards", "Optical centre to pan axis"),
                "localize": QtCore.QT_TRANSLATE_NOOP("Wizards",
                                                     "Omnidirectional localization")}


def stale_sentence(error, box: str | None = None) -> str:
    """A `core.errors.StaleInput` as the application says it: what is stale, since when,
    why, and which wizard computes it again; `box` names the check box that uses what is
    stale anyway, where the window has one (the command line's --allow-stale)."""
    translate = QtCore.QCoreApplication.translate
    what = translated(error.label)
    wizard = translate("Wizards", STEP_WIZARDS.get(error.step, error.step))
    if box is None:
        template = translate("Results", "{what} cannot be used: stale since {since} "
                             "({because}). Take them again with the wizard {wizard}.")
    else:
        template = translate("Results", "{what} cannot be used: stale since {since} "
                             "({because}). Take them again with the wizard {wizard}, or tick "
                             "“{box}” to use them anyway.")
    return template.format(what=what[:1].upper() + what[1:], since=error.since,
                           because=translated(error.because), wizard=wizard, box=box)


class CameraViews(QtWidgets.QGridLayout):
    """Cameras' latest images side by side (`columns` of them a row: all by default),
    each under its name, at most `picture_px` (width, height) and at least four fifths
    of it (the sweeps show what the cameras take as they take it)."""

    def __init__(self, names, columns: int | None = None,
                 picture_px: tuple[int, int] = (200, 160)):
        super().__init__()
        self.pictures, self.picture_px = {}, picture_px
        columns = columns or len(names)
        for k, name in enumerate(names):
            box = QtWidgets.QGroupBox(name)
            picture = QtWidgets.QLabel(self.tr("no image"))
            picture.setAlignment(QtCore.Qt.AlignCenter)
            picture.setMinimumSize(*(round(0.8 * side) for side in picture_px))
            QtWidgets.QVBoxLayout(box).addWidget(picture)
            self.addWidget(box, k // columns, k % columns)
            self.pictures[name] = picture

    def show_image(self, name: str, path: Path | None) -> None:
        """Camera `name`'s image at `path` (none: "no image")."""
        from core.detection.depth import display_copy
        from core.detection.images import read_image
        from core.detection.points import NotFound

        picture = self.pictures[name]
        try:
            grey = display_copy(read_image(path)) if path is not None else None
        except (OSError, NotFound):
            grey = None
        if grey is None:
            picture.clear()
            picture.setText(self.tr("no image"))
            picture.setToolTip("")
            return
        image = QtGui.QImage(grey.data, grey.shape[1], grey.shape[0], grey.strides[0],
                             QtGui.QImage.Format_Grayscale8).copy()
        picture.setPixmap(QtGui.QPixmap.fromImage(image).scaled(
            *self.picture_px, QtCore.Qt.KeepAspectRatio, QtCore.Qt.SmoothTransformation))
        picture.setToolTip(path.name)
