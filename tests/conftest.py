"""Shared fixtures: the real photographs of ../shared/data, image-set factories, a clean cache."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

SHARED_DATA = Path(__file__).resolve().parents[2] / "shared" / "data"


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    """Every test gets its own detection cache, never the user's."""
    monkeypatch.setenv("ROTVIS_CACHE_DIR", str(tmp_path / "detection-cache"))


@pytest.fixture
def shared_data():
    """The folder of real calibration photographs; tests skip where it is absent."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"the shared photographs are not here ({SHARED_DATA} is absent)")
    return SHARED_DATA


def write_manifest(folder: Path, targets: dict, frames: list[dict], cameras=None) -> Path:
    """Write an imageset.yaml into `folder` and return its path."""
    cameras = cameras or {name: {} for name in dict.fromkeys(f["camera"] for f in frames)}
    doc = {"rotvis_imageset": 1, "targets": targets, "cameras": cameras, "frames": frames}
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "imageset.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


@pytest.fixture
def photo_set(tmp_path, shared_data):
    """Factory: an intrinsics image set of photographs from one shared folder."""

    def make(folder: str, target: dict, pattern: str = "*.jpg", camera: str = "main") -> Path:
        images = sorted((shared_data / folder).glob(pattern))
        assert images, f"no {pattern} in {folder}"
        frames = [{"image": str(p), "camera": camera, "target": "board", "role": "intrinsics"}
                  for p in images]
        return write_manifest(tmp_path / f"set-{folder}", {"board": target}, frames)

    return make
