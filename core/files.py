"""Reading YAML safely and writing files whole or not at all.

Every file rotvis writes goes through `write_atomically`: the content goes to a
temporary file in the destination folder, is flushed to disk, and is renamed over
the destination, so a crash or a full disk never leaves half a file behind.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml

from core.errors import InputError, SchemaError


def write_atomically(path: str | os.PathLike, data: str | bytes) -> None:
    """Write `data` to `path` whole or not at all."""
    write_with(path, lambda tmp: Path(tmp).write_bytes(data.encode() if isinstance(data, str)
                                                       else data))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_with(path: str | os.PathLike, writer: Callable[[str], object]) -> None:
    """Call `writer(temporary_path)` and rename the result to `path` if it succeeds.

    The temporary file keeps `path`'s extension, for writers (such as OpenCV's
    FileStorage) that choose the format by it.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError("the folder to write into does not exist", str(folder))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=folder)
    os.close(fd)
    try:
        writer(tmp)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # as an ordinary new file, not mkstemp's 0600
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_text(path: str | os.PathLike) -> str:
    """A text file's contents (UTF-8, a byte-order mark allowed); InputError when it is
    missing or unreadable."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError("file not found", str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the file ({exc})", str(path)) from None


def read_yaml(path: str | os.PathLike) -> object:
    """Load a YAML file with the safe loader; missing or malformed files raise InputError."""
    path = Path(path)
    text = read_text(path)
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark else str(path)
        problem = getattr(exc, "problem", None) or "malformed"
        raise SchemaError(f"not valid YAML ({problem})", where) from None


def check_schema(document: object, key: str, supported: int, path: str | os.PathLike,
                 what: str) -> dict:
    """Check that `document` is a rotvis file of kind `key` in a version we can read."""
    if not isinstance(document, dict) or key not in document:
        raise SchemaError(f"not a rotvis {what} (no '{key}' key)", str(path))
    version = document[key]
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise SchemaError(f"'{key}' must be a positive integer, got {version!r}", str(path))
    if version > supported:
        raise SchemaError(
            f"written by a newer rotvis ({what} schema {version}); this version reads up to "
            f"{supported}: please upgrade", str(path))
    return document


def plain(value: object) -> object:
    """Turn numpy arrays and scalars (nested in dicts, lists, tuples) into plain Python."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def dump_yaml(document: dict) -> str:
    """YAML text of a plain document: mappings in block style, number lists inline."""
    return yaml.safe_dump(plain(document), sort_keys=False, default_flow_style=None,
                          allow_unicode=True, width=100)


def write_png(path: str | os.PathLike, image) -> None:
    """Write an image (numpy array) as PNG, whole or not at all."""
    import cv2

    def encode(tmp: str) -> None:
        if not cv2.imwrite(tmp, image):
            raise OSError(f"cannot write {path}")

    write_with(path, encode)
