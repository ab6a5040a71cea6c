"""Asking the operator at the rig from a job's thread (`app.gui.operator_prompt`): the
question shown in a real dialog on the UI thread while the job waits; Continue lets
the job go on, Stop ends it, and a job stopped meanwhile takes its question back."""

from __future__ import annotations

import threading

import pytest

from app.gui.operator_prompt import OperatorPrompt
from app.gui.qt import QtCore, QtWidgets
from core.errors import Cancelled
from core.messages import say

SENTENCE = say("Move the board {target!r} to its place {place} of {places}: wholly in view "
               "of {cameras}, at another distance and tilt than before, and leave it still",
               target="ref", place=2, places=12, cameras="main, aux1")


@pytest.fixture
def page(qtbot):
    widget = QtWidgets.QWidget()
    qtbot.addWidget(widget)
    widget.show()
    return widget


def _ask_in_a_thread(prompt):
    """Ask from another thread, as a job does; what it came to ("went on" or the error)."""
    outcome = []

    def job():
        try:
            prompt(SENTENCE)
            outcome.append("went on")
        except Cancelled as exc:
            outcome.append(exc)

    thread = threading.Thread(target=job)
    thread.start()
    return thread, outcome


def _dialog(qtbot, prompt):
    qtbot.waitUntil(lambda: prompt.dialog is not None and prompt.dialog.isVisible(),
                    timeout=5000)
    return prompt.dialog


@pytest.mark.parametrize("answer", ["Continue", "Stop"])
def test_the_job_waits_for_the_operator(page, qtbot, answer):
    prompt = OperatorPrompt(page, lambda: False)
    thread, outcome = _ask_in_a_thread(prompt)
    dialog = _dialog(qtbot, prompt)
    assert dialog.text() == ("Move the board 'ref' to its place 2 of 12: wholly in view of "
                             "main, aux1, at another distance and tilt than before, and "
                             "leave it still.")
    qtbot.wait(300)
    assert thread.is_alive() and not outcome  # waiting while the window stays live
    [button] = [b for b in dialog.buttons() if b.text() == answer]
    qtbot.mouseClick(button, QtCore.Qt.LeftButton)
    thread.join(timeout=5)
    assert not thread.is_alive()
    if answer == "Continue":
        assert outcome == ["went on"]
    else:
        assert isinstance(outcome[0], Cancelled)


def test_a_job_stopped_meanwhile_takes_its_question_back(page, qtbot):
    stopped = threading.Event()
    prompt = OperatorPrompt(page, stopped.is_set)
    thread, outcome = _ask_in_a_thread(prompt)
    dialog = _dialog(qtbot, prompt)
    stopped.set()  # the rig's Stop, elsewhere in the window
    thread.join(timeout=5)
    assert isinstance(outcome[0], Cancelled)
    qtbot.waitUntil(lambda: not dialog.isVisible(), timeout=5000)
    assert prompt.dialog is None
