"""What every wizard shares: closing it (Esc, Cancel, the window's close button) while a
job of one of its pages runs asks first, and a closed wizard leaves nothing running.

A job is the work in flight (a sweep, a fit); what it has written stays (image sets are
written after every frame), so the question is whether to stop it, not whether to lose
files. A closed wizard halts the rig too, when it was given one: an abandoned job must
not go on turning it.
"""

from __future__ import annotations

from app.gui.qt import QtCore, QtWidgets


class RigWizard(QtWidgets.QWizard):
    """`rig`: the rig's devices (`devices.rig_devices.RigDevices`), or None."""

    written = QtCore.Signal(str)  # the calibration file, when it has been written

    def __init__(self, log, rig=None, parent=None):
        super().__init__(parent)
        self.log, self.rig = log, rig
        self.setWizardStyle(QtWidgets.QWizard.ModernStyle)
        # a job page commits what it computes, and moves on by itself: its button reads
        # as every page's Next, not as "Commit"
        self.setButtonText(QtWidgets.QWizard.CommitButton,
                           self.buttonText(QtWidgets.QWizard.NextButton))

    def workers(self) -> list:
        """Every page's job worker (a page keeps its own as `worker`) not ended yet."""
        workers = (getattr(self.page(page_id), "worker", None) for page_id in self.pageIds())
        return [worker for worker in workers if worker is not None and worker.active]

    def reject(self) -> None:
        """Closed by the operator: asked first while a job runs; then every job cancelled
        (the rig halted if one ran)."""
        if self.workers() and not self.confirm_close():
            return
        super().reject()

    def done(self, result: int) -> None:
        self._cancel(self.workers())
        super().done(result)

    def confirm_close(self) -> bool:
        """The operator's answer to "stop the work and close?"."""
        answer = QtWidgets.QMessageBox.question(
            self, self.windowTitle(),
            self.tr("This wizard is still working. Stop the work and close it? What it "
                    "has taken and written so far is kept."),
            QtWidgets.QMessageBox.Yes | QtWidgets.QMessageBox.No, QtWidgets.QMessageBox.No)
        return answer == QtWidgets.QMessageBox.Yes

    def _cancel(self, workers: list) -> None:
        if workers and self.rig is not None:
            from app.gui.stopping import stop_rig

            stop_rig(self.rig)
        for worker in workers:
            worker.cancel()
