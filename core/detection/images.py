"""Detection in image files: one file (decoded, checked, its result cached by content),
and many on a process pool, with progress.

Every file gives a `Detection`, found or not with the reason; a bad image is never an
exception. Results are cached per image content, target and detector version.
"""

from __future__ import annotations

import hashlib
import json
import os
from concurrent.futures import as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from core import MOST_IMAGE_PIXELS
from core.detection.points import DETECTOR_VERSION, NotFound, detect_target
from core.files import MOST_IMAGE_BYTES, read_regular, remove_leftover_files, write_atomically
from core.geometry.targets import Target
from core.jobs import Job, Progress
from core.messages import say, sentence_document, sentence_from_document
from core.workers import usable_cpus, worker_pool


@dataclass(frozen=True, eq=False)
class Detection:
    """What one image gave. `points_px` (N, 2) and `ids` (N,) index target.object_points();
    `sigma_scale` (N,): each point's position error over that of a cleanly found point of
    its image (1 for those, more for the corners the refinement found less well:
    core.detection.refinement), None where every point counts as clean (a Detection made
    without it)."""

    image: str
    found: bool
    reason: str = ""
    image_size: tuple[int, int] | None = None  # (width, height) px
    points_px: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    ids: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    cached: bool = False
    digest: str = ""  # SHA-256 of the file's bytes (empty when it could not be read)
    cache_note: str = ""  # why its cache entry was not taken, when it was there but wrong
    sigma_scale: np.ndarray | None = None

    def point_sigma_scale(self) -> np.ndarray:
        """`sigma_scale`, with 1 for every point where it is None (N,)."""
        return np.ones(len(self.ids)) if self.sigma_scale is None else self.sigma_scale


# Pillow's names of the formats OpenCV decodes whose header Pillow reads (the others,
# such as Radiance HDR and PAM, are left to OpenCV's own limit, MOST_IMAGE_PIXELS too)
HEADER_FORMATS = ("PNG", "JPEG", "BMP", "DIB", "TIFF", "PPM", "GIF", "WEBP", "JPEG2000",
                  "SUN", "AVIF")


def header_size(data: bytes) -> tuple[int, int] | None:
    """The (width, height) px an image file's header says, read without decoding it
    (Pillow's lazy open: PNG's IHDR, JPEG's SOF, BMP's, TIFF's and PNM's headers, ...);
    None when its format is none of HEADER_FORMATS or its header is unreadable."""
    import io
    import warnings

    from PIL import Image, UnidentifiedImageError

    Image.MAX_IMAGE_PIXELS = None  # rotvis bounds the size itself, naming both sizes
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a header Pillow finds odd: OpenCV decides
        try:
            with Image.open(io.BytesIO(data), formats=HEADER_FORMATS) as image:
                return image.size
        except (UnidentifiedImageError, OSError, SyntaxError, ValueError, EOFError):
            return None


DEEP_ENTRY = "-d16"  # in the cache entries' names of files of more than 8 bits


def is_deep(data: bytes) -> bool:
    """Whether an image file's header says 16 bits a sample, which `_decode` keeps
    (uint16): a PNG's IHDR bit depth; for the other formats, Pillow's raw mode of the
    file's data (TIFF's I;16N and RGB;16N, PNM's I;16B, ...)."""
    import io
    import warnings

    from PIL import Image, UnidentifiedImageError

    if data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR" and len(data) > 24:
        return data[24] == 16
    Image.MAX_IMAGE_PIXELS = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            with Image.open(io.BytesIO(data), formats=HEADER_FORMATS) as image:
                args = image.tile[0].args if image.tile else ""
                raw = args if isinstance(args, str) else next(
                    (a for a in args or () if isinstance(a, str)), "")
                return image.mode.startswith("I;16") or ";16" in raw
        except (UnidentifiedImageError, OSError, SyntaxError, ValueError, EOFError):
            return False


def _decode(data: bytes, largest: tuple[int, int] | None = None) -> np.ndarray:
    """The grey image of a file's bytes at its depth: uint8, or uint16 for a 16-bit file
    (a camera of 10 to 16 bits: core.detection.depth); a file of another depth (a float
    TIFF, say) in 8 bits, as OpenCV reduces it. NotFound saying why when there is none.
    An image larger than `largest` (width, height) px, its camera's size, or without it
    of more than MOST_IMAGE_PIXELS, is refused by its header's size before it is decoded."""
    import cv2

    if not data:
        raise NotFound(say("empty file"))
    head = data[:8]
    if head.startswith(b"\xff\xd8") and not data.rstrip(b"\x00\r\n ").endswith(b"\xff\xd9"):
        raise NotFound(say("truncated JPEG file (no end marker)"))
    if head.startswith(b"\x89PNG") and b"IEND" not in data[-16:]:
        raise NotFound(say("truncated PNG file (no IEND chunk)"))
    size = header_size(data)
    if size is not None:
        _check_not_too_large(size, largest)
    buffer = np.frombuffer(data, np.uint8)
    try:
        image = cv2.imdecode(buffer, cv2.IMREAD_GRAYSCALE | cv2.IMREAD_ANYDEPTH)
        if image is not None and image.dtype not in (np.uint8, np.uint16):
            image = cv2.imdecode(buffer, cv2.IMREAD_GRAYSCALE)
    except cv2.error:  # over OpenCV's own limit (MOST_IMAGE_PIXELS), or broken
        image = None
    if image is None:
        raise NotFound(say("not an image file that OpenCV can decode"))
    return image


def _check_not_too_large(size: tuple[int, int], largest: tuple[int, int] | None) -> None:
    """TooLarge when an image of `size` (width, height) px is larger than `largest`, or,
    without it, has more than MOST_IMAGE_PIXELS."""
    width, height = size
    if largest is not None:
        if width > largest[0] or height > largest[1]:
            raise TooLarge(say("the image is {width} × {height} px, larger than its camera's "
                               "{largest_width} × {largest_height} px: not decoded",
                               width=width, height=height, largest_width=largest[0],
                               largest_height=largest[1]), size)
    elif width * height > MOST_IMAGE_PIXELS:
        raise TooLarge(say("the image is {width} × {height} px, more than the {most:.0f} "
                           "megapixels rotvis decodes: not decoded", width=width,
                           height=height, most=MOST_IMAGE_PIXELS / 1e6), size)


class TooLarge(NotFound):
    """An image refused by its header's size, `size` (width, height) px, before decoding."""

    def __init__(self, reason: str, size: tuple[int, int]):
        super().__init__(reason)
        self.size = size


class BadCacheEntry(Exception):
    """A cache entry that is there but cannot be taken: it does not parse, or does not
    match its checksum (edited, damaged, or an entry of another image or target)."""

    def __init__(self, path: Path):
        self.path = path
        super().__init__(str(path))


class DetectionCache:
    """Detections stored per image content and target, so a rerun skips the work.

    One small JSON file per (image bytes, target, detector version) in `folder`; a reason
    is kept with its template and parameters (`core.messages.say`), so that it reads in
    the application's language when it comes from the cache too. Each entry carries the
    SHA-256 of its content and of what it was computed from (the image's bytes digest,
    the target, the detector's version): an entry edited so that it still parses, or put
    under another image's name, no longer matches it and is not taken (`BadCacheEntry`).
    It guards against accidents, not against someone who recomputes the checksum.
    """

    FORMAT = 2  # entries of format 1 had no checksum: they are not looked at
    # The folders whose leftover temporary entries (of writers killed before they were
    # done) this process removed, at its first write there: a write does not look for its
    # own (`write_with`'s `tidy`), which costs a listing of the whole cache a write.
    _swept: ClassVar[set[Path]] = set()

    def __init__(self, folder: str | os.PathLike):
        self.folder = Path(folder)

    @staticmethod
    def default_folder() -> Path:
        """$ROTVIS_CACHE_DIR, else $XDG_CACHE_HOME/rotvis/detections, else ~/.cache/..."""
        if os.environ.get("ROTVIS_CACHE_DIR"):
            return Path(os.environ["ROTVIS_CACHE_DIR"])
        base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        return Path(base) / "rotvis" / "detections"

    def _file(self, digest: str, target: Target, deep: bool = False) -> Path:
        """The entry of the image whose bytes have SHA-256 `digest`, for `target`; `deep`:
        a file of more than 8 bits (`is_deep`), whose entries are apart (before rotvis
        detected at full depth, such a file was detected in 8 bits under the same
        detector version)."""
        return self.folder / (f"{digest}-{target.key()}-v{DETECTOR_VERSION}"
                              f"{DEEP_ENTRY if deep else ''}-c{self.FORMAT}.json")

    @staticmethod
    def _checksum(content: dict, digest: str, target: Target, deep: bool = False) -> str:
        """The SHA-256 of an entry's content and of what it is computed from."""
        text = json.dumps({"content": content, "image_sha256": digest,
                           "target": target.key(), "detector_version": DETECTOR_VERSION,
                           **({"depth": DEEP_ENTRY} if deep else {})}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    def get(self, digest: str, target: Target, image: str, deep: bool = False
            ) -> Detection | None:
        """The cached detection, None when there is none; BadCacheEntry when the entry
        does not parse or does not match its checksum."""
        path = self._file(digest, target, deep)
        try:
            text = path.read_text()
        except OSError:
            return None
        try:
            doc = json.loads(text)
            checksum = doc.pop("checksum")
            if checksum != self._checksum(doc, digest, target, deep):
                raise BadCacheEntry(path)
            reason = sentence_from_document(doc.get("reason_says"), doc["reason"])
            return Detection(image=image, found=bool(doc["found"]), reason=reason,
                             image_size=tuple(doc["image_size"]),
                             points_px=np.array(doc["points_px"], float).reshape(-1, 2),
                             ids=np.array(doc["ids"], int), cached=True, digest=digest,
                             sigma_scale=np.array(doc["sigma_scale"], float)
                             if doc.get("sigma_scale") is not None else None)
        except (ValueError, KeyError, TypeError, AttributeError):
            raise BadCacheEntry(path) from None

    def put(self, digest: str, target: Target, detection: Detection, deep: bool = False
            ) -> None:
        says = sentence_document(detection.reason)
        doc = {"found": detection.found, "reason": detection.reason,
               **({"reason_says": says} if says else {}),
               "image_size": list(detection.image_size),
               "points_px": detection.points_px.tolist(), "ids": detection.ids.tolist(),
               "sigma_scale": None if detection.sigma_scale is None
               else detection.sigma_scale.tolist()}
        doc["checksum"] = self._checksum(json.loads(json.dumps(doc)), digest, target, deep)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            if self.folder not in DetectionCache._swept:
                remove_leftover_files(self.folder, ".json")
                DetectionCache._swept.add(self.folder)
            write_atomically(self._file(digest, target, deep), json.dumps(doc), durable=False,
                             tidy=False)
        except OSError:
            pass  # a cache that cannot be written only costs time


def read_image(path: str | os.PathLike, largest: tuple[int, int] | None = None
               ) -> np.ndarray:
    """The grey image in the file at `path` at its depth, as detection reads it (`_decode`:
    uint8, or uint16 for a 16-bit file); OSError when it cannot be read, NotFound saying
    why when it is no image rotvis decodes (`largest`: as `_decode`'s)."""
    return _decode(read_regular(path, MOST_IMAGE_BYTES), largest)


def image_size(path: str | os.PathLike) -> tuple[int, int] | None:
    """The (width, height) px of the image file at `path`, from its header where rotvis
    reads it (`header_size`), else decoded; None when it cannot be read or decoded (the
    detection then says why)."""
    try:
        data = read_regular(path, MOST_IMAGE_BYTES)
        if size := header_size(data):
            return size
        gray = _decode(data)
    except (OSError, NotFound):
        return None
    return gray.shape[1], gray.shape[0]


def detect_file(path: str | os.PathLike, target: Target, cache_folder: str | None = None,
                label: str | None = None, largest: tuple[int, int] | None = None
                ) -> Detection:
    """Detect `target` in one image file; never raises for a bad image, says why instead.
    `largest`: its camera's image size (width, height) px, where known: a larger image is
    refused before it is decoded (without it, one of more than MOST_IMAGE_PIXELS)."""
    label = label or str(path)
    try:
        data = read_regular(path, MOST_IMAGE_BYTES)
    except FileNotFoundError:
        return Detection(label, False, say("file not found"))
    except OSError as exc:
        return Detection(label, False, say("cannot read the file ({reason})",
                                             reason=exc.strerror or str(exc)))
    cache = DetectionCache(cache_folder) if cache_folder else None
    digest = hashlib.sha256(data).hexdigest()
    deep = is_deep(data) if cache else False
    note = ""
    try:
        if cache and (hit := cache.get(digest, target, label, deep)):
            return hit
    except BadCacheEntry as exc:
        note = say("its cached detection {entry} does not match its checksum (edited or "
                   "damaged): detected again", entry=str(exc.path))
    try:
        gray = _decode(data, largest)
    except TooLarge as exc:  # its size is known: a camera's intrinsics can be checked on it
        return Detection(label, False, exc.reason, exc.size, digest=digest, cache_note=note)
    except NotFound as exc:
        return Detection(label, False, exc.reason, digest=digest, cache_note=note)
    size = (gray.shape[1], gray.shape[0])
    try:
        points, ids, scale = detect_target(gray, target)
        result = Detection(label, True, "", size, points, ids, digest=digest, cache_note=note,
                           sigma_scale=scale)
    except NotFound as exc:
        result = Detection(label, False, exc.reason, size, digest=digest, cache_note=note)
    if cache:
        cache.put(digest, target, result, deep)
    return result


def detect_files(tasks: list[tuple[str, Target, str]], *, workers: int | None = None,
                 cache_folder: str | None = None, stage: str = "detecting",
                 largest: list[tuple[int, int] | None] | None = None) -> Job[list[Detection]]:
    """Detect in many images on a process pool; yields Progress, returns Detections in order.

    tasks: (file path, target, label) per image; the label names it in reports.
    largest: per task, its camera's image size where known (`detect_file`).
    workers: processes (default: every processor this process may use, `usable_cpus`);
    1 runs in this process. Progress comes as each image is done.
    """
    total = len(tasks)
    largest = largest or [None] * total
    results: list[Detection | None] = [None] * total
    workers = workers or usable_cpus()
    yield Progress(stage, 0, total)
    if workers == 1 or total <= 1:
        for k, (path, target, label) in enumerate(tasks):
            results[k] = detect_file(path, target, cache_folder, label, largest[k])
            yield Progress(stage, k + 1, total, label)
        return results
    # No cv2.setNumThreads in the workers: in a forked child it deadlocks when the parent
    # has used OpenCV's thread pool (seen with OpenCV 5.1); OpenCV itself copes with fork.
    with worker_pool(min(workers, total)) as pool:
        futures = {pool.submit(detect_file, path, target, cache_folder, label, largest[k]): k
                   for k, (path, target, label) in enumerate(tasks)}
        for done, future in enumerate(as_completed(futures), start=1):
            k = futures[future]
            results[k] = future.result()
            yield Progress(stage, done, total, results[k].image)
    return results
