"""The headless pipeline on rendered images recovers the twin's true intrinsics."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from app.cli.main import main


def test_simulate_then_batch_recovers_the_truth(rendered, shared_detections, tmp_path, capsys):
    """The set `rotvis simulate intrinsics --seed 3` writes (rendered and detected once,
    shared with the test below), calibrated beside its manifest by `rotvis batch`."""
    from tests.conftest import copied

    folder = copied(rendered("intrinsics", 3), tmp_path)
    out = folder / "calibration.yaml"
    assert main(["batch", str(folder), "-o", str(out), "-q"]) == 0
    truth = yaml.safe_load((folder / "truth.yaml").read_text())["cameras"]["main"]
    doc = yaml.safe_load(out.read_text())
    found = doc["cameras"]["main"]
    made = found["provenance"]  # the images were the twin's: every result says so
    assert made["simulated"] is True and made["by"] == "rotvis batch"
    assert made["image_set"] == "imageset.yaml" and found["state"] == "valid"
    k, k_true = np.array(found["camera_matrix"]), np.array(truth["camera_matrix"])
    std = found["focal_std_px"] + found["principal_point_std_px"]
    errors = [k[0, 0] - k_true[0, 0], k[1, 1] - k_true[1, 1], k[0, 2] - k_true[0, 2],
              k[1, 2] - k_true[1, 2]]
    for error, sigma in zip(errors, std, strict=True):
        assert abs(error) < 4 * sigma
    assert abs(k[0, 0] / k_true[0, 0] - 1) < 1e-3 and abs(k[1, 1] / k_true[1, 1] - 1) < 1e-3
    assert abs(k[0, 2] - k_true[0, 2]) < 0.5 and abs(k[1, 2] - k_true[1, 2]) < 0.5
    assert found["rms_px"] < 0.1
    assert found["views_used"] == 15


def test_unknown_scenario(tmp_path, capsys):
    assert main(["simulate", "moonwalk", "-o", str(tmp_path / "x")]) == 2
    assert "unknown scenario 'moonwalk'" in capsys.readouterr().err


def test_scenario_list(capsys):
    assert main(["simulate", "--list"]) == 0
    assert "intrinsics" in capsys.readouterr().out


@pytest.mark.parametrize("missing", [["simulate", "intrinsics"], ["simulate"]])
def test_simulate_needs_scenario_and_folder(capsys, missing):
    assert main(missing) == 2


def test_an_image_listed_twice_counts_once(rendered, shared_detections, tmp_path, capsys):
    """Every image entered twice (a copy under another name) gives what each once gives,
    and says so: counted twice, every sigma shrank by 1/sqrt(2). One image entered 15
    times is one view, too few."""
    import shutil

    from tests.conftest import copied

    folder = copied(rendered("intrinsics", 3), tmp_path)
    once = tmp_path / "once.yaml"
    assert main(["intrinsics", str(folder), "-o", str(once), "-q"]) == 0
    doc = yaml.safe_load((folder / "imageset.yaml").read_text())
    frames = doc["frames"]
    copies = []
    for k, frame in enumerate(frames):
        shutil.copy(folder / frame["image"], folder / f"copy{k}.png")
        copies.append(dict(frame, image=f"copy{k}.png"))
    doc["frames"] = frames + copies
    (folder / "imageset.yaml").write_text(yaml.safe_dump(doc))
    twice = tmp_path / "twice.yaml"
    assert main(["intrinsics", str(folder), "-o", str(twice)]) == 0
    err = capsys.readouterr().err
    assert err.count("; counted once") == len(frames)
    first = frames[0]["image"]
    assert any("copy0.png: the same image as " in line and line.endswith(f"{first}; counted once")
               for line in err.splitlines())
    found, reference = (yaml.safe_load(p.read_text())["cameras"]["main"] for p in (twice, once))
    assert found["views_used"] == reference["views_used"] == 15
    assert found["focal_std_px"] == pytest.approx(reference["focal_std_px"], rel=1e-6)

    for k in range(15):
        shutil.copy(folder / first, folder / f"same{k}.png")
    doc["frames"] = [dict(frames[0], image=f"same{k}.png") for k in range(15)]
    (folder / "imageset.yaml").write_text(yaml.safe_dump(doc))
    assert main(["intrinsics", str(folder), "-o", str(tmp_path / "one.yaml")]) == 2
    err = capsys.readouterr().err
    assert "camera main: 1 usable view(s)" in err
