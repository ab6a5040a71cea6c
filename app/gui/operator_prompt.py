"""Asking the operator, from a job's thread, to do something at the rig (move a board to
its next place) and waiting for the answer, while the window stays live: the question
crosses to the UI thread as a signal, the answer comes back through an event."""

from __future__ import annotations

import threading
from collections.abc import Callable

from app.gui.i18n import translated
from app.gui.qt import QtCore, QtWidgets
from core.errors import Cancelled

WAIT_S = 0.1  # how often the waiting job looks whether it was stopped meanwhile


class OperatorPrompt(QtCore.QObject):
    """Made on the UI thread, beside `parent` (the page the job runs on). Called from the
    job's thread with a sentence of core's: shows it in a dialog (Continue, Stop) and
    returns once the operator answers Continue; raises `core.errors.Cancelled` when the
    operator answers Stop or `stopped()` says the job was stopped meanwhile (the dialog
    then closes)."""

    asked = QtCore.Signal(object)
    withdrawn = QtCore.Signal()

    def __init__(self, parent: QtWidgets.QWidget, stopped: Callable[[], bool]):
        super().__init__(parent)
        self.parent_widget, self.stopped = parent, stopped
        self._answered = threading.Event()
        self._go_on = False
        self.dialog: QtWidgets.QMessageBox | None = None
        self.asked.connect(self._show)
        self.withdrawn.connect(self._withdraw)

    def __call__(self, sentence) -> None:
        self._answered.clear()
        self.asked.emit(sentence)
        while not self._answered.wait(WAIT_S):
            if self.stopped():
                self.withdrawn.emit()
                raise Cancelled("stopped while the operator was asked")
        if not self._go_on:
            raise Cancelled("the operator stopped")

    def _show(self, sentence) -> None:
        self.dialog = box = QtWidgets.QMessageBox(self.parent_widget)
        box.setIcon(QtWidgets.QMessageBox.Information)
        box.setWindowTitle(self.tr("At the rig"))
        box.setText(self.tr("{request}.").format(request=translated(sentence)))
        go_on = box.addButton(self.tr("Continue"), QtWidgets.QMessageBox.AcceptRole)
        box.addButton(self.tr("Stop"), QtWidgets.QMessageBox.RejectRole)
        box.setDefaultButton(go_on)
        box.finished.connect(lambda _: self._answer(box.clickedButton() is go_on))
        box.open()

    def _answer(self, go_on: bool) -> None:
        self._go_on, self.dialog = go_on, None
        self._answered.set()

    def _withdraw(self) -> None:
        if self.dialog is not None:
            dialog, self.dialog = self.dialog, None
            dialog.done(0)
