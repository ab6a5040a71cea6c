"""Reading files safely (regular files only, of bounded size; YAML with the safe loader)
and writing files whole or not at all.

Every file rotvis writes goes through `write_atomically`: the content goes to a
temporary file in the destination folder, is flushed to disk, and is renamed over
the destination, so a crash or a full disk never leaves half a file behind.
"""

from __future__ import annotations

import errno
import os
import shutil
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml

from core.errors import InputError, SchemaError
from core.messages import say
from core.workers import process_running


def write_atomically(path: str | os.PathLike, data: str | bytes, durable: bool = True,
                     tidy: bool = True) -> None:
    """Write `data` to `path` whole or not at all; `durable`: on the disk before it takes
    the name; `tidy`: what killed writers of `path` left removed first (`write_with`)."""
    write_with(path, lambda tmp: Path(tmp).write_bytes(data.encode() if isinstance(data, str)
                                                       else data), durable, tidy)


def current_umask() -> int:
    """The process's umask (read by setting it and back)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_with(path: str | os.PathLike, writer: Callable[[str], object],
               durable: bool = True, tidy: bool = True) -> None:
    """Call `writer(temporary_path)` and rename the result to `path` if it succeeds;
    `durable`: synced to the disk first, so that a power cut leaves the old file or the
    new one (not for what can be made again, such as the detection cache, whose entries
    a checksum guards: a sync costs a detection a millisecond of CPU and the disk's wait).
    `tidy`: first remove the temporary files that killed writers of `path` left
    (`remove_leftovers`, which lists the folder); a folder of many files, such as the
    detection cache, sweeps itself once instead (`remove_leftover_files`): listing
    20,000 cache entries at every write took 18.7 ms a write, more than a decoding.

    The temporary file keeps `path`'s extension, for writers (such as OpenCV's
    FileStorage) that choose the format by it.

    An OS error (a full disk, a read-only or forbidden folder) is raised as an OSError
    that names `path`, not the temporary file, and says that it could not be written.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(say("the folder to write into does not exist"), str(folder))
    if tidy:
        remove_leftovers(folder, f".{path.name}.")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=path.suffix,
                                   dir=folder)
    except OSError as exc:
        raise _not_written(exc, path) from None
    os.close(fd)
    try:
        writer(tmp)
        if durable:
            with open(tmp, "rb+") as f:
                os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~current_umask())  # as an ordinary new file, not mkstemp's 0600
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise _not_written(exc, path) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _not_written(exc: OSError, path: Path) -> OSError:
    """`exc` as an OSError of the same kind that names `path` and says it was not written."""
    reason = exc.strerror or str(exc)
    return OSError(exc.errno, say("cannot be written ({reason})", reason=reason), str(path))


def check_writable(folder: str | os.PathLike) -> None:
    """InputError, before any work, unless a file can be made in `folder`: that it is
    missing, read-only or not the user's to write, naming it. A file is made and removed
    to find out (permissions alone do not say: root ignores them, a read-only mount
    refuses them all)."""
    folder = Path(folder) if str(folder) else Path(".")
    if not folder.is_dir():
        raise InputError(say("the folder to write into does not exist"), str(folder))
    try:
        fd, probe = tempfile.mkstemp(prefix=f".rotvis-check.{os.getpid()}.", dir=folder)
    except OSError as exc:
        raise InputError(say("cannot write into this folder ({reason})",
                             reason=exc.strerror or str(exc)), str(folder)) from None
    os.close(fd)
    os.unlink(probe)


def check_folder_writable(folder: str | os.PathLike) -> None:
    """`check_writable` for an output folder that may not exist yet: the folder, else the
    nearest one above it, where it will be made."""
    folder = Path(folder).absolute()
    while not folder.exists() and folder.parent != folder:
        folder = folder.parent
    check_writable(folder)


def remove_leftovers(folder: Path, prefix: str) -> None:
    """Remove what writers killed before they finished left in `folder`: files or folders
    named `prefix` + the writer's process id + "." + anything, whose process is gone (a
    live writer's are its own). POSIX only: elsewhere they stay."""
    if os.name != "posix":
        return
    try:  # names, not Paths: a detection cache of 5000 entries took 10.5 ms a write
        names = [name for name in os.listdir(folder) if name.startswith(prefix)]
    except OSError:
        return
    for name in names:
        _remove_if_its_writer_is_gone(folder / name, name[len(prefix):].split(".", 1)[0])


def remove_leftover_files(folder: Path, suffix: str) -> None:
    """`remove_leftovers` for the temporary files of every file that `write_with` writes
    into `folder` with the extension `suffix`, at one listing of the folder: named "." +
    the file's name + "." + the writer's process id + "." + a random part without dots +
    `suffix`."""
    if os.name != "posix":
        return
    try:
        names = [name for name in os.listdir(folder)
                 if name.startswith(".") and name.endswith(suffix)]
    except OSError:
        return
    for name in names:
        parts = name[:len(name) - len(suffix)].rsplit(".", 2)
        if len(parts) == 3:
            _remove_if_its_writer_is_gone(folder / name, parts[1])


def _remove_if_its_writer_is_gone(entry: Path, pid: str) -> None:
    """Remove `entry` (a file or a folder) where `pid` is a process id and that process is
    gone."""
    if pid.isdigit() and not process_running(int(pid)):
        if entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry, ignore_errors=True)
        else:
            entry.unlink(missing_ok=True)


SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml's parser where PyYAML
# was built with it (the same documents, 5 times quicker: the twin's truth.yaml of 76 kB
# 0.24-0.36 s of CPU with PyYAML's own, 0.04-0.07 s with libyaml's), PyYAML's own otherwise;
# and its emitter, which writes the same text (every YAML file of a test run's build/
# compared) 5 times quicker: an acquisition writes its manifest after every shot
SAFE_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)

MOST_IMAGE_BYTES = 1 << 30  # 1 GiB: far above any real image (100 megapixels of 16 bits: 200 MB)
MOST_TEXT_BYTES = 256 << 20  # a manifest or a calibration file


def read_regular(path: str | os.PathLike, most_bytes: int) -> bytes:
    """The bytes of a regular file of at most `most_bytes`; OSError otherwise, whose
    strerror says why. A device such as /dev/zero reads without end and a FIFO blocks
    until something writes to it: neither is a file rotvis reads (opened without
    blocking, and looked at before any read)."""
    descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                         | getattr(os, "O_BINARY", 0))
    with os.fdopen(descriptor, "rb") as file:
        info = os.fstat(descriptor)
        if not stat.S_ISREG(info.st_mode):
            raise OSError(errno.EINVAL, f"not a regular file but {_kind(info.st_mode)}")
        if info.st_size > most_bytes:
            raise OSError(errno.EFBIG, f"{info.st_size / 2**20:.0f} MiB, over the "
                                       f"{most_bytes / 2**20:.0f} MiB rotvis reads")
        # its size and a byte more, then the rest if it grew: a read of `most_bytes` would
        # set aside that much memory first (0.5 ms for an image of 0.5 MB, against 0.2 ms)
        data = file.read(info.st_size + 1)
        if len(data) > info.st_size:
            data += file.read(most_bytes + 1 - len(data))
    if len(data) > most_bytes:
        raise OSError(errno.EFBIG, f"it grew over the {most_bytes / 2**20:.0f} MiB rotvis "
                                   "reads while being read")
    return data


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "no ordinary file"


def read_bytes(path: str | os.PathLike, most_bytes: int = MOST_TEXT_BYTES) -> bytes:
    """A file's bytes (`read_regular`); InputError when it is missing or unreadable."""
    try:
        return read_regular(path, most_bytes)
    except FileNotFoundError:
        raise InputError(say("file not found"), str(path)) from None
    except OSError as exc:
        raise InputError(say("cannot read the file ({reason})", reason=exc.strerror or str(exc)),
                         str(path)) from None


def read_text(path: str | os.PathLike, kind: str | None = None) -> str:
    """A text file's contents (UTF-8, a byte-order mark allowed); InputError when it is
    missing or unreadable (`read_bytes`). `kind`: the kind of file expected ("calibration
    file"); a binary file (an image named by mistake) is then a SchemaError saying that it
    is not one."""
    path = Path(path)
    try:
        return read_bytes(path).decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        if kind:
            raise SchemaError(say("not a {kind}: it holds binary data, not text (an image?)",
                                  kind=kind), str(path)) from None
        raise InputError(say("cannot read the file ({reason})", reason=str(exc)),
                         str(path)) from None


def read_yaml(path: str | os.PathLike, kind: str | None = None) -> object:
    """Load a YAML file with the safe loader (`SAFE_LOADER`); missing or malformed files
    raise InputError (`read_text`, of `kind`)."""
    path = Path(path)
    text = read_text(path, kind)
    try:
        return yaml.load(text, Loader=SAFE_LOADER)
    except yaml.YAMLError as exc:
        raise yaml_error(exc, path) from None


def yaml_error(exc: yaml.YAMLError, path: str | os.PathLike) -> SchemaError:
    """What PyYAML found wrong in the file at `path`, naming its line."""
    mark = getattr(exc, "problem_mark", None)
    where = f"{path}:{mark.line + 1}" if mark else str(path)
    problem = getattr(exc, "problem", None) or "malformed"
    return SchemaError(say("not valid YAML ({problem})", problem=problem), where)


def check_schema(document: object, key: str, supported: int, path: str | os.PathLike,
                 what: str) -> dict:
    """Check that `document` is a rotvis file of kind `key` in a version we can read."""
    if not isinstance(document, dict) or key not in document:
        raise SchemaError(say("not a rotvis {kind} (no '{key}' key)", kind=what, key=key),
                          str(path))
    version = document[key]
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise SchemaError(say("'{key}' must be a positive integer, got {version!r}", key=key,
                              version=version), str(path))
    if version > supported:
        raise SchemaError(say(
            "written by a newer rotvis ({kind} schema {version}); this version reads up to "
            "{supported}: please upgrade", kind=what, version=version, supported=supported),
            str(path))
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
    return yaml.dump(plain(document), Dumper=SAFE_DUMPER, sort_keys=False,
                     default_flow_style=None, allow_unicode=True, width=100)


def write_png(path: str | os.PathLike, image) -> None:
    """Write an image (numpy array) as PNG, whole or not at all (encoded in memory, so
    that a full disk is an OSError naming the file, which OpenCV's own writing hides):
    uint8 as an 8-bit PNG, uint16 (a camera of 10 to 16 bits) as a 16-bit one, losslessly."""
    import cv2

    encoded, data = cv2.imencode(".png", image)
    if not encoded:
        raise ValueError(f"OpenCV cannot encode this image as PNG ({path})")
    write_atomically(path, data.tobytes())
