"""The headless pipeline on rendered images recovers the twin's true intrinsics."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from app.cli.main import main


def test_simulate_then_batch_recovers_the_truth(tmp_path, capsys):
    folder = tmp_path / "sim"
    assert main(["simulate", "intrinsics", "-o", str(folder), "--seed", "3"]) == 0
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
