"""Validity and provenance on the command line, as a user meets them: the main camera
moves, the axes go stale, localization refuses them until they are taken again (or the
user asks for them, which the result records); every result of the twin's images says
it is simulated and which set it came from."""

from __future__ import annotations

import yaml

from app.cli.main import main
from core.calibration.document import load_calibration
from core.reporting.chain import calibration_chain, next_step


def _run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_stale_axes_are_refused_until_taken_again(tmp_path, capsys, rendered,
                                                   shared_detections):
    axes, localize = rendered("axes", 5), rendered("localize", 3)
    intrinsics = tmp_path / "intrinsics.yaml"  # the cameras' true intrinsics, given by hand
    truth = yaml.safe_load((axes / "truth.yaml").read_text())
    intrinsics.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {
        name: {k: entry[k] for k in ("image_size", "camera_matrix", "dist_coeffs")}
        for name, entry in truth["cameras"].items()}}))
    calibration = tmp_path / "calibration.yaml"
    assert _run(["batch", str(axes), "--steps", "rig,axes", "-o", str(calibration), "--calib",
                 str(intrinsics), "-q"], capsys)[0] == 0
    first = load_calibration(calibration)
    made = first.turntable.provenance
    assert made.simulated and made.by == "rotvis batch" and made.image_set.manifest == (
        axes / "imageset.yaml").resolve() and len(made.image_set.sha256) == 64
    assert first.registration.provenance.id in made.inputs
    assert first.rig.provenance.id in made.inputs
    assert all(s.provenance.simulated for s in (first.rig, first.registration, first.turntable))
    assert not any(c.provenance.simulated for c in first.cameras.values())  # typed in

    # the operator moves the camera on its stage and says so
    code, out, _ = _run(["moved", str(calibration), "--because",
                         "the main camera was moved by hand, 2 mm forward"], capsys)
    assert code == 0 and "now stale:" in out and "the turntable's axes" in out
    moved = load_calibration(calibration)
    assert moved.turntable.is_stale and moved.registration.is_stale
    assert not moved.rig.is_stale and not moved.cameras["main"].is_stale

    # the chain at a glance (the main window's): what is done, simulated, stale, next
    assert next_step(calibration_chain(first, ["main"])).key == "offset"
    chain = calibration_chain(moved, ["main"])
    state = {(step.key, step.camera): step for step in chain}
    assert state["intrinsics", "main"].state == "done"  # typed in, not simulated
    assert state["rig", None].state == "simulated"
    assert state["axes", None].state == "stale"
    assert "moved by hand, 2 mm forward" in state["axes", None].because
    assert state["offset", None].state == "not done"
    assert next_step(chain).key == "registration"  # the first that no longer holds

    positions = tmp_path / "positions.csv"
    code, out, err = _run(["localize", str(localize), "--calib", str(calibration), "-o",
                           str(positions), "-q"], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith("rotvis: error: the turntable's axes: stale since ")
    assert "the main camera was moved by hand, 2 mm forward" in err
    assert "run the axes step again, or give --allow-stale" in err
    assert not positions.exists()

    # an export reads them too: the rig's URDF is refused, or written when allowed and
    # the stale sections named; the camera's intrinsics, still valid, are written
    urdf = tmp_path / "rig.urdf"
    code, out, err = _run(["export", str(calibration), "--format", "urdf", "-o", str(urdf)],
                          capsys)
    assert code == 2 and err.count("\n") == 1 and not urdf.exists()
    assert err.startswith("rotvis: error: the main camera's registration: stale since ")
    code, out, err = _run(["export", str(calibration), "--format", "urdf", "-o", str(urdf),
                           "--allow-stale"], capsys)
    assert code == 0 and urdf.exists()
    assert "the turntable's axes: stale since" in err and "moved by hand" in err
    assert "exported as allowed (--allow-stale)" in err
    code, out, err = _run(["export", str(calibration), "--format", "opencv", "-o",
                           str(tmp_path / "main.yaml")], capsys)
    assert code == 0 and err == ""

    # asked for explicitly: used, and the result says so and is stale itself
    forced = tmp_path / "forced.yaml"
    assert _run(["batch", str(localize), "--steps", "localize", "--calib", str(calibration),
                 "-o", str(forced), "--allow-stale", "-q"], capsys)[0] == 0
    located = load_calibration(forced).localization
    assert located.is_stale and "--allow-stale" in located.validity.stale_because
    assert any("the turntable's axes" in used for used in located.provenance.stale_inputs_used)
    assert located.provenance.simulated
    # the same --calib again does not make the stale axes valid
    assert load_calibration(forced).turntable.is_stale

    # the axes taken again: valid, and localization works
    assert _run(["batch", str(axes), "--steps", "rig,axes", "-o", str(calibration), "-q"],
                capsys)[0] == 0
    again = load_calibration(calibration)
    assert not again.turntable.is_stale and again.turntable.provenance.id != made.id
    assert _run(["localize", str(localize), "--calib", str(calibration), "-o",
                 str(positions), "-q"], capsys)[0] == 0
    assert positions.exists()


def test_every_command_says_simulated_and_names_its_images(tmp_path, capsys, rendered,
                                                            shared_detections):
    """intrinsics, offset (and batch): each section of the twin's images is marked
    simulated, made by that command from that set; a result given in by hand is not."""
    offset = rendered("offset", 3, sweep_deg=(-9.0, 9.0, 1.5))
    calibration = tmp_path / "calibration.yaml"
    given = tmp_path / "given.yaml"  # the main camera's intrinsics typed in by hand
    truth = yaml.safe_load((offset / "truth.yaml").read_text())["cameras"]["main"]
    given.write_text(yaml.safe_dump({"rotvis_calibration": 1, "cameras": {"main": {
        k: truth[k] for k in ("image_size", "camera_matrix", "dist_coeffs")}}}))
    assert _run(["offset", str(offset), "--calib", str(given), "-o", str(calibration), "-q"],
                capsys)[0] == 0
    written = load_calibration(calibration)
    assert not written.cameras["main"].provenance.simulated  # typed in: not simulated
    made = written.offset.provenance
    assert made.simulated and made.by == "rotvis offset"
    assert made.inputs == (written.cameras["main"].provenance.id,)
    assert made.image_set.manifest == (offset / "imageset.yaml").resolve()
    report = tmp_path / "report.html"
    assert _run(["report", str(calibration), "-o", str(report)], capsys)[0] == 0
    page = report.read_text()
    assert "Results here come from simulated images" in page and "rotvis offset" in page
