"""`rotvis gui`: start the application, or save screenshots of it and exit.

Screenshots are taken in a throw-away project with throw-away settings, so that they
neither show nor change the operator's. With `every_page`, each wizard is walked from
its first page to its last on the simulated rig, as an operator would (a few minutes:
it renders and calibrates for real), for the documentation in both languages.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import sys
import tempfile
import time
from pathlib import Path


def missing_display(environment=None, platform: str | None = None) -> str | None:
    """Why Qt cannot open a window here, as a sentence, or None. On Linux Qt's default
    platform needs an X server (DISPLAY) or Wayland (WAYLAND_DISPLAY); without either it
    aborts the process with a core dump, so this is asked first."""
    environment = os.environ if environment is None else environment
    platform = sys.platform if platform is None else platform
    if not platform.startswith("linux"):
        return None
    chosen = environment.get("QT_QPA_PLATFORM", "")
    if chosen.startswith("wayland"):
        return None if environment.get("WAYLAND_DISPLAY") else (
            "QT_QPA_PLATFORM asks for Wayland but WAYLAND_DISPLAY is not set")
    if chosen and not chosen.startswith("xcb"):
        return None  # offscreen, vnc, eglfs...: Qt's own business
    if environment.get("DISPLAY") or (not chosen and environment.get("WAYLAND_DISPLAY")):
        return None
    return ("the desktop application needs a display, and neither DISPLAY nor "
            "WAYLAND_DISPLAY is set: start it in a desktop session, or under xvfb-run "
            "(screenshots also work with QT_QPA_PLATFORM=offscreen)")


X11_SOCKETS = "/tmp/.X11-unix"  # where an X server listens for display :N, as XN
X11_TCP_PORT = 6000  # and on the network, display host:N at port 6000 + N
ANSWER_S = 2.0  # how long a display's server is waited for
DISPLAY_ADVICE = ("start the application in a desktop session, or under xvfb-run "
                  "(screenshots also work with QT_QPA_PLATFORM=offscreen)")


def x11_display(environment=None, platform: str | None = None) -> str | None:
    """The X display that Qt would open its windows on (DISPLAY, where QT_QPA_PLATFORM is
    xcb, or unset without WAYLAND_DISPLAY, on Linux), or None."""
    environment = os.environ if environment is None else environment
    platform = sys.platform if platform is None else platform
    chosen = environment.get("QT_QPA_PLATFORM", "")
    display = environment.get("DISPLAY", "")
    if (not platform.startswith("linux") or not display
            or (chosen and not chosen.startswith("xcb"))
            or (not chosen and environment.get("WAYLAND_DISPLAY"))):
        return None
    return display


def silent_display(environment=None, platform: str | None = None,
                   sockets: str = X11_SOCKETS) -> str | None:
    """Why the X server of DISPLAY does not answer, as one sentence, where Qt would open
    its windows on it (QT_QPA_PLATFORM xcb, or unset without WAYLAND_DISPLAY); else None.
    Qt's xcb plugin that cannot connect aborts the process with a core dump and a hint
    about libxcb-cursor0 (DISPLAY=:99 and no server behind it), so this is asked first:
    a connection to the server's socket (`sockets`/XN, or port 6000 + N of its host);
    whether the server lets Qt in is `refused_display`'s question."""
    import re

    display = x11_display(environment, platform)
    if display is None:
        return None
    named = re.fullmatch(r"(?P<host>[^:]*):(?P<number>\d+)(?:\.\d+)?", display)
    if named is None:
        return f"DISPLAY={display} names no display (as :0 or host:0 would): {DISPLAY_ADVICE}"
    host, number = named["host"], int(named["number"])
    if host in ("", "unix"):
        said = f"{sockets}/X{number}"
        for address in (said, "\0" + said):  # its file, or Linux's abstract name
            with contextlib.suppress(OSError), socket.socket(socket.AF_UNIX) as probe:
                probe.settimeout(ANSWER_S)
                probe.connect(address)
                return None
    else:
        said = f"{host} port {X11_TCP_PORT + number}"
        with contextlib.suppress(OSError), socket.create_connection(
                (host, X11_TCP_PORT + number), timeout=ANSWER_S):
            return None
    return (f"no X server answers on DISPLAY={display} (nothing listens at {said}): "
            f"{DISPLAY_ADVICE}")


def refused_display(display: str, timeout_s: float = ANSWER_S) -> str | None:
    """Why the X server of `display` does not let Qt in, as one sentence, or None: a
    connection made as Qt's xcb plugin makes it (libxcb's xcb_connect, with the
    authorization of XAUTHORITY), which an X server that listens but refuses the client
    fails (Qt then aborts the process, as it does with no server at all), and which a
    listener that never answers leaves waiting past `timeout_s`. libxcb writes the
    server's reason for a refusal to standard error: it is caught and said in the
    sentence. None too where libxcb cannot be loaded: Qt's own message about its
    libraries is then the right one."""
    import ctypes
    import ctypes.util
    import threading

    try:
        xcb = ctypes.CDLL(ctypes.util.find_library("xcb") or "libxcb.so.1")
    except OSError:
        return None
    xcb.xcb_connect.restype = ctypes.c_void_p
    xcb.xcb_connect.argtypes = [ctypes.c_char_p, ctypes.c_void_p]
    xcb.xcb_connection_has_error.argtypes = [ctypes.c_void_p]
    xcb.xcb_disconnect.argtypes = [ctypes.c_void_p]
    outcome: list[int] = []

    def connect() -> None:
        connection = xcb.xcb_connect(display.encode(), None)
        outcome.append(xcb.xcb_connection_has_error(connection))
        xcb.xcb_disconnect(connection)

    sys.stderr.flush()
    kept_stderr = os.dup(2)
    with tempfile.TemporaryFile() as said_by_xcb:
        os.dup2(said_by_xcb.fileno(), 2)
        try:
            attempt = threading.Thread(target=connect, name="rotvis-x11-probe", daemon=True)
            attempt.start()
            attempt.join(timeout_s)
        finally:
            os.dup2(kept_stderr, 2)
            os.close(kept_stderr)
        said_by_xcb.seek(0)
        reason = " ".join(said_by_xcb.read().decode(errors="replace").split())
    if not outcome:
        return (f"the X server of DISPLAY={display} does not answer within "
                f"{timeout_s:g} s: {DISPLAY_ADVICE}")
    if outcome[0]:
        authority = os.environ.get("XAUTHORITY", "~/.Xauthority")
        return (f"the X server of DISPLAY={display} refuses the connection "
                f"({reason or 'no reason given'}; XAUTHORITY={authority}): {DISPLAY_ADVICE}")
    return None


def collected_in_the_gui_thread():
    """Python's garbage collected on a timer of the UI thread instead of wherever an
    allocation happens to trigger it: jobs run Python on worker threads, and a Qt object
    left in a reference cycle (pyqtgraph's items make many) destroyed from one of them
    can crash Qt. pyqtgraph's collector, kept alive by the caller while the application
    runs."""
    from pyqtgraph.util.garbage_collector import GarbageCollector

    return GarbageCollector(interval=1.0)


ENDING_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                       if hasattr(signal, name))


@contextlib.contextmanager
def closed_on_signals(window):
    """While inside, Ctrl-C, SIGTERM and SIGHUP close `window` (the main window: it stops
    the rig before it goes, `MainWindow.closeEvent`) instead of ending the process on
    the spot. Python runs a signal's handler only when it next runs Python code, which
    Qt's event loop may not do for long: the signal is also written to a socket that Qt
    watches (`signal.set_wakeup_fd`, a QSocketNotifier), so that it is acted on at
    once. Yields the list of the signals received."""
    from app.gui.qt import QtCore

    received: list[int] = []
    reader, writer = socket.socketpair()
    reader.setblocking(False)
    writer.setblocking(False)

    def on_wakeup() -> None:
        try:
            numbers = [n for n in reader.recv(64) if n in ENDING_SIGNALS]
        except BlockingIOError:
            return
        if numbers:
            received.extend(numbers)
            window.close()

    notifier = QtCore.QSocketNotifier(reader.fileno(), QtCore.QSocketNotifier.Read)
    notifier.activated.connect(on_wakeup)
    previous_fd = signal.set_wakeup_fd(writer.fileno())
    previous = {number: signal.signal(number, lambda *_: None) for number in ENDING_SIGNALS}
    try:
        yield received
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        signal.set_wakeup_fd(previous_fd)
        notifier.setEnabled(False)
        reader.close()
        writer.close()


def run_gui(screenshot_dir: str | None = None, simulated: bool = False,
            language: str | None = None, every_page: bool = False, rig=None) -> int:
    """The application, on the configured hardware or (`simulated`, or none configured)
    on the simulated rig, in `language` (default: the saved choice, else the system's);
    the simulated rig shows `rig` (a `core.twin.rig.Rig`; default: the built-in one).
    InputError, before Qt is started, where there is no display to open it on. Ended
    by Ctrl-C, SIGTERM or SIGHUP, it closes as its window does and then raises
    KeyboardInterrupt, noting what it stopped; closed, it says on standard error what
    it stopped."""
    from core.errors import InputError

    display = x11_display()
    problem = missing_display() or silent_display() or (
        refused_display(display) if display else None)
    if problem:
        raise InputError(problem)
    from app.gui import fonts, i18n
    from app.gui.main_window import MainWindow
    from app.gui.qt import QtCore, QtWidgets

    app = QtWidgets.QApplication.instance() or QtWidgets.QApplication(sys.argv[:1])
    collector = collected_in_the_gui_thread()  # noqa: F841 - it collects while it lives
    fonts.register_chinese_font(app)
    if screenshot_dir is None:
        settings = QtCore.QSettings("rotvis", "rotvis")
        i18n.install_translators(language or i18n.choose_language(settings))
        window = MainWindow(settings, simulated=simulated, rig=rig)
        window.show()
        with closed_on_signals(window) as received:
            status = app.exec()
        if received:
            interrupted = KeyboardInterrupt()
            for sentence in window.stopped_on_close:
                interrupted.add_note(sentence)
            raise interrupted
        for sentence in window.stopped_on_close:
            print(f"rotvis: {sentence}", file=sys.stderr)
        return status
    i18n.install_translators(language or "en")
    folder = Path(screenshot_dir)
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="rotvis-screenshots-") as scratch:
        settings = QtCore.QSettings(str(Path(scratch) / "settings.ini"),
                                    QtCore.QSettings.IniFormat)
        settings.setValue("project", str(Path(scratch) / "project"))
        window = MainWindow(settings, simulated=True, rig=rig)
        window.show()
        if every_page:
            save_every_page(window, folder)
        else:
            save_screenshots(window, folder)
        window.close()
    return 0


def _shoot(widget, path: Path) -> Path:
    from app.gui.qt import QtWidgets

    QtWidgets.QApplication.processEvents()
    widget.grab().save(str(path))
    return path


def save_screenshots(window, folder: Path) -> list[Path]:
    """PNGs of the main window and of each wizard's first page."""
    written = [_shoot(window, folder / "main_window.png")]
    for name, open_wizard in (("intrinsics_wizard", window.open_intrinsics),
                              ("axes_wizard", window.open_axes),
                              ("offset_wizard", window.open_offset),
                              ("localize_wizard", window.open_localize)):
        wizard = open_wizard()
        written.append(_shoot(wizard, folder / f"{name}.png"))
        wizard.reject()
    return written


def wait_until(condition, timeout_s: float, what: str) -> None:
    """Let the application run until `condition()` holds; RuntimeError naming `what` if
    it does not within `timeout_s`."""
    from app.gui.qt import QtWidgets

    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise RuntimeError(f"screenshots: {what} did not happen in {timeout_s:.0f} s")
        QtWidgets.QApplication.processEvents()
        time.sleep(0.01)


def tour_intrinsics(window, folder: Path) -> list[Path]:
    """Live capture with the simulated operator, the calibration, the results."""
    wizard = window.open_intrinsics()
    shots = [_shoot(wizard, folder / "intrinsics_1_source.png")]
    wizard.next()
    live = wizard.page(1)
    wait_until(lambda: live.guide is not None and len(live.guide.views) >= 7, 180,
               "taking seven live views")
    live.automatic.setChecked(False)  # the views the budget's advice is of, kept
    wait_until(lambda: live.advice is not None
               and live.advice.views == len(live.guide.views), 60, "the focal lengths' budget")
    shots.append(_shoot(wizard, folder / "intrinsics_2_live.png"))
    live.automatic.setChecked(True)
    wizard.next()
    shots.append(_shoot(wizard, folder / "intrinsics_3_calibrating.png"))
    wait_until(lambda: wizard.currentId() == 3, 300, "the intrinsics calibration")
    shots.append(_shoot(wizard, folder / "intrinsics_4_results.png"))
    wizard.accept()
    return shots


def tour_axes(window, folder: Path) -> list[Path]:
    """Seed 001's procedure taken by the simulated rig, fitted, drawn."""
    wizard = window.open_axes()
    shots = [_shoot(wizard, folder / "axes_1_source.png")]
    wizard.next()
    wait_until(lambda: wizard.page(1).bar.value() > 0, 600, "the axes images starting")
    shots.append(_shoot(wizard, folder / "axes_2_fitting.png"))
    wait_until(lambda: wizard.currentId() == 2, 900, "the rig and axes fit")
    shots.append(_shoot(wizard, folder / "axes_3_results.png"))
    wizard.accept()
    return shots


def tour_offset(window, folder: Path) -> list[Path]:
    """The turntable homed (the sweep turns pan at tilt 0), the planned sweep, measured,
    the move drawn, aligned with the stage, verified."""
    homed = []
    window.homed.connect(homed.append)
    window.home_turntable()
    wait_until(lambda: homed, 120, "homing the turntable")
    if not homed[0]:
        raise RuntimeError("screenshots: the simulated turntable did not home")
    wizard = window.open_offset()
    plan = wizard.page(0)
    plan.accuracy.setValue(0.1)
    planned = []
    plan.planned.connect(lambda: planned.append(True))
    plan.plan()
    wait_until(lambda: planned, 120, "the plan")
    shots = [_shoot(wizard, folder / "offset_1_plan.png")]
    wizard.next()
    shots.append(_shoot(wizard, folder / "offset_2_measuring.png"))
    wait_until(lambda: wizard.currentId() == 2, 300, "the offset sweep")
    result = wizard.page(2)
    shots.append(_shoot(wizard, folder / "offset_3_result.png"))
    result.align_button.click()
    wait_until(lambda: result.aligned is not None, 600, "the alignment")
    shots.append(_shoot(wizard, folder / "offset_4_aligned.png"))
    wizard.accept()
    return shots


def tour_localize(window, folder: Path) -> list[Path]:
    """Two positions of the simulated circle grid aimed at, captured, located, and
    compared with their distance as a laser tracker would give it (the twin's)."""
    import numpy as np

    wizard = window.open_localize()
    capture = wizard.page(0)
    rig = window.devices.rig
    centres = {}
    for count, (name, azimuth) in enumerate((("P01", 40.0), ("P02", -100.0)), start=1):
        capture.azimuth.setValue(azimuth)
        capture.place_target()
        placed = rig.targets["dots"]
        centres[name] = placed.pose_in_world.apply(placed.target.object_points().mean(axis=0))
        capture.turn()
        wait_until(lambda: capture.in_view, 120, "aiming at the target")
        capture.position.setText(name)
        wait_until(lambda: capture.position_plan is not None or capture.refusal.text(), 60,
                   "the position's plan")
        capture.capture_button.click()
        wait_until(lambda n=count: capture.frames == n, 60, "the capture")
    shots = [_shoot(wizard, folder / "localize_1_capture.png")]
    wizard.next()
    wait_until(lambda: wizard.currentId() == 2, 300, "the localization")
    reference = folder / "reference_distances.csv"
    reference.write_text("from,to,distance_mm\nP01,P02,"
                         f"{np.linalg.norm(centres['P01'] - centres['P02']):.3f}\n")
    wizard.page(2).compare(str(reference))
    reference.unlink()
    shots.append(_shoot(wizard, folder / "localize_2_positions.png"))
    wizard.accept()
    return shots


def tour_main_window(window, folder: Path) -> list[Path]:
    """The main window with what the tours calibrated, and its dialogs."""
    shots = [_shoot(window, folder / "main_window.png")]
    for name, open_dialog in (("hardware_dialog", window.open_hardware),
                              ("target_screen_dialog", window.open_target_screen),
                              ("export_dialog", window.open_export),
                              ("guide", window.show_guide)):
        dialog = open_dialog()
        shots.append(_shoot(dialog, folder / f"{name}.png"))
        dialog.reject()
    return shots


# in an operator's order on this rig: the offset's alignment moves the main camera, so it
# comes after the localization that uses the axes found in its frame
TOURS = (tour_intrinsics, tour_axes, tour_localize, tour_offset, tour_main_window)


def save_every_page(window, folder: Path) -> list[Path]:
    """PNGs of every page of every wizard, walked end to end, and of the main window
    with the results and its dialogs."""
    return [shot for tour in TOURS for shot in tour(window, folder)]
