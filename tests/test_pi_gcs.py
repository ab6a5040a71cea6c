"""The pi-gcs driver against the emulated controller over a real pseudo-terminal: every
command, and every fault the issue names."""

from __future__ import annotations

import subprocess
import sys
import threading
import time

import pytest

from core.errors import DeviceError, InputError
from devices.emulators.pi_gcs import EmulatedAxis, PiGcsEmulator
from devices.emulators.pty_server import PtyServer
from devices.registry import open_controller


def _wait_until(condition, timeout_s: float = 10.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "the condition never came true"
        time.sleep(0.02)


@pytest.fixture
def server():
    with PtyServer(PiGcsEmulator()) as served:
        yield served


@pytest.fixture
def controller(server):
    connected = open_controller("pi-gcs", server.port)
    yield connected
    connected.close()


def test_identity_axes_and_limits(controller):
    assert "Physik Instrumente" in controller.identity
    assert controller.axes() == ["1", "2"]
    assert (controller.limits("2").low, controller.limits("2").high) == (-90.0, 90.0)
    assert controller.query("POS?") == ["1=0.000000", "2=0.000000"]  # a multi-line answer


def test_home_move_and_read_back(controller):
    for axis in controller.axes():
        controller.home(axis)
    assert controller.status()["axes"]["1"]["referenced"]
    controller.set_velocity("1", 200.0)
    assert controller.velocity("1") == 200.0
    assert controller.move_to("1", -37.5) == pytest.approx(-37.5)
    assert controller.on_target("1") and controller.position("1") == pytest.approx(-37.5)
    controller.move_to("2", 80.0, wait=False)
    assert not controller.on_target("2")  # 90 deg/s: still on its way for most of a second
    _wait_until(lambda: controller.on_target("2"))
    assert controller.position("2") == pytest.approx(80.0)


def test_stop_in_the_middle_of_a_move(controller):
    controller.home("1")
    controller.move_to("1", 170.0, wait=False)
    time.sleep(0.3)
    controller.stop()
    stopped = controller.position("1")
    time.sleep(0.2)
    assert 5 < stopped < 170 and controller.position("1") == stopped
    assert controller.query("ERR?") == ["0"]  # the stop's error 10 was read and cleared


def test_the_controllers_own_error(controller):
    with pytest.raises(DeviceError, match="MOV 1 10.000000 failed: error 5") as raised:
        controller.move_to("1", 10.0)  # not referenced yet
    assert "unreferenced axis" in raised.value.said


def test_a_move_past_the_limits_moves_nothing(controller):
    controller.home("2")
    with pytest.raises(InputError, match="past its limits .-90 to 90 deg.; nothing moved"):
        controller.move_to("2", 95.0)
    assert controller.position("2") == 0.0


def test_a_move_that_does_not_arrive_in_time_is_stopped(server, controller):
    server.emulator.axes["1"] = EmulatedAxis(-180.0, 180.0, velocity=5.0)
    controller.home("1")
    with pytest.raises(DeviceError, match="did not reach 90 within 0.3 s; stopped at"):
        controller.move_to("1", 90.0, timeout_s=0.3)
    here = controller.position("1")
    time.sleep(0.2)
    assert 0 < here < 90 and controller.position("1") == here  # stopped on its way


def test_no_port_and_a_busy_port(server, controller):
    with pytest.raises(DeviceError, match="cannot open the port .No such file or directory"):
        open_controller("pi-gcs", "/dev/rotvis-no-such-port")
    with pytest.raises(DeviceError, match="cannot open the port"):
        open_controller("pi-gcs", server.port)  # the fixture's driver holds it


def test_a_controller_that_stops_answering(server, controller):
    server.emulator.mute = True
    with pytest.raises(DeviceError, match="no answer within 1 s"):
        controller.position("1")
    server.emulator.mute = False
    assert controller.position("1") == 0.0  # and it recovers when it answers again


def test_a_controller_answering_noise_from_the_start_is_refused_at_connect(server,
                                                                          controller):
    """It had been accepted, its noise taken for an axis name."""
    controller.close()
    server.emulator.garbage = True
    with pytest.raises(DeviceError, match="answer to SAI. names no axes") as raised:
        open_controller("pi-gcs", server.port)
    assert raised.value.said == "\\x15#?!@\\xff"


def test_a_controller_that_answers_garbage(server, controller):
    server.emulator.garbage = True
    with pytest.raises(DeviceError, match="not axis=value") as raised:
        controller.position("1")
    assert raised.value.said == "\\x15#?!@\\xff"  # escaped: printable anywhere


def test_a_disconnect_in_the_middle_of_a_move(server, controller):
    controller.home("1")
    server.emulator.axes["1"].velocity = 20.0
    threading.Timer(0.2, server.disconnect).start()
    with pytest.raises(DeviceError, match="connection was lost"):
        controller.move_to("1", 120.0, timeout_s=5.0)


def test_a_hang_up_from_two_threads_closes_each_descriptor_once(monkeypatch):
    """A timer's disconnect and the fixture's close at once (as in the test above) once
    closed the pseudo-terminal's descriptors twice: the second close hit a pipe the next
    test had just opened under the same number."""
    import os

    real_close, closed = os.close, []

    def recorded(fd):
        closed.append(fd)
        time.sleep(0.01)  # widen the window between two closers
        real_close(fd)

    for _ in range(20):
        server = PtyServer(PiGcsEmulator())
        closed.clear()
        start = threading.Barrier(2)

        def hang_up(server=server, start=start):
            start.wait()
            server.close()

        hang_ups = [threading.Thread(target=hang_up) for _ in range(2)]
        monkeypatch.setattr(os, "close", recorded)
        for thread in hang_ups:
            thread.start()
        for thread in hang_ups:
            thread.join()
        monkeypatch.setattr(os, "close", real_close)
        assert len(closed) == len(set(closed)) == 2, closed


def test_the_device_commands_against_rotvis_device_emulate(capsys):
    """`rotvis device emulate pi-gcs` in its own process, driven by the other commands."""
    from app.cli.main import main

    emulator = subprocess.Popen([sys.executable, "-m", "app", "device", "emulate", "pi-gcs"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        port = emulator.stdout.readline().strip()
        common = ["--driver", "pi-gcs", "--port", port]
        assert main(["device", "home", *common]) == 0
        assert main(["device", "move", *common, "--axis", "1", "--to", "30"]) == 0
        capsys.readouterr()
        assert main(["device", "position", *common, "--json"]) == 0
        assert capsys.readouterr().out.replace(" ", "").replace("\n", "") == \
            '{"1":30.0,"2":0.0}'
        assert main(["device", "move", *common, "--axis", "2", "--to", "120"]) == 2
        assert "past its limits" in capsys.readouterr().err
        assert main(["device", "stop", *common]) == 0
        assert main(["device", "position", "--driver", "pi-gcs", "--port",
                     "/dev/rotvis-no-such-port"]) == 1
        assert capsys.readouterr().err.count("\n") == 1
        assert main(["device", "position", "--driver", "nope", "--port", port]) == 2
        capsys.readouterr()
        assert main(["device", "list", "--json"]) == 0
        assert "pi-gcs" in capsys.readouterr().out
    finally:
        emulator.terminate()
        emulator.wait(timeout=5)
    assert emulator.returncode == 0
