"""Finding a target's points in images, fast on large images, with sub-pixel accuracy.

Strategy for every image: find the target on a reduced copy (large images only;
detection cost grows with the pixel count, accuracy does not need it), then refine
every point at full resolution (corners by `cv2.cornerSubPix`, dots by a grey-level
centroid), then check the result (points distinct, the grid locally regular, no
point dragged off by the refinement). If the reduced copy fails, the full image is
tried before giving up. Each result says why when the target is not found.

Points are in pixels with the origin at the centre of the top-left pixel (OpenCV).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from core.files import write_atomically
from core.jobs import Job, Progress
from core.targets import Target

DETECTOR_VERSION = 3  # bump when a change alters detections, to invalidate caches
DETECT_LONG_SIDE_PX = 1000  # the reduced copy's long side, roughly
LIVE_LONG_SIDE_PX = 640  # the live view's reduced copy
MIN_CHARUCO_CORNERS = 6
SMOOTHING_PER_SPACING = 0.06  # Gaussian sigma before corner refinement, per px of square


@dataclass(frozen=True, eq=False)
class Detection:
    """What one image gave. `points_px` (N, 2) and `ids` (N,) index target.object_points()."""

    image: str
    found: bool
    reason: str = ""
    image_size: tuple[int, int] | None = None  # (width, height) px
    points_px: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    ids: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    cached: bool = False


class NotFound(Exception):
    """The target is not in the image; the message says what failed."""


# --- one image -------------------------------------------------------------------------

def detect_target(gray: np.ndarray, target: Target) -> tuple[np.ndarray, np.ndarray]:
    """Points (N, 2) px and their ids (N,) of `target` in a greyscale image; raise NotFound."""
    import cv2

    height, width = gray.shape
    factor = max(1, round(max(width, height) / DETECT_LONG_SIDE_PX))
    attempts = [factor, 1] if factor > 1 else [1]
    failure = ""
    for f in attempts:
        small = gray if f == 1 else cv2.resize(gray, (width // f, height // f),
                                               interpolation=cv2.INTER_AREA)
        try:
            points, ids = _find(small, target)
        except NotFound as exc:
            failure = str(exc)
            continue
        start = (points + 0.5) * f - 0.5  # pixel centres of the reduced copy, in full pixels
        refined = _refine(gray, start, ids, target)
        _check(start, refined, ids, target, f)
        if target.kind == "chessboard" and _turned_over(gray, refined, target):
            refined = refined[::-1].copy()  # the same corners, numbered from the other end
        return refined, ids
    raise NotFound(failure)


def detect_live(gray: np.ndarray, target: Target) -> tuple[np.ndarray, np.ndarray]:
    """Where `target`'s points roughly are (N, 2) px in the full image, and their ids, for
    a live view: on a copy reduced to about LIVE_LONG_SIDE_PX with the quick searches
    only and no refinement, so a frame without the target costs little; raise NotFound.
    The points are good to a pixel or two: detect_target measures."""
    import cv2

    height, width = gray.shape
    factor = max(1, round(max(width, height) / LIVE_LONG_SIDE_PX))
    small = gray if factor == 1 else cv2.resize(gray, (width // factor, height // factor),
                                                interpolation=cv2.INTER_AREA)
    points, ids = _find(small, target, thorough=False)
    return (points + 0.5) * factor - 0.5, ids


def _find(gray: np.ndarray, target: Target,
          thorough: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The points on `gray` by OpenCV's finders; `thorough` tries the slower ones too."""
    import cv2

    size = target.pattern_size
    if target.kind == "chessboard":
        flags = (cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
                 | cv2.CALIB_CB_FAST_CHECK)
        ok, corners = cv2.findChessboardCorners(gray, size, flags=flags)
        if not ok and thorough:
            ok, corners = cv2.findChessboardCornersSB(gray, size,
                                                      flags=cv2.CALIB_CB_NORMALIZE_IMAGE)
        if not ok:
            raise NotFound(f"no {size[0]}x{size[1]} chessboard found")
        return corners.reshape(-1, 2).astype(float), np.arange(target.point_count)
    if target.kind in ("circles", "acircles"):
        grid = cv2.CALIB_CB_SYMMETRIC_GRID if target.kind == "circles" else \
            cv2.CALIB_CB_ASYMMETRIC_GRID
        default, relaxed = cv2.SimpleBlobDetector_create(), _relaxed_blob_detector(gray.shape)
        searches = ((default, grid), (default, grid | cv2.CALIB_CB_CLUSTERING),
                    (relaxed, grid), (relaxed, grid | cv2.CALIB_CB_CLUSTERING))
        for detector, flags in searches if thorough else searches[:1]:
            ok, centres = cv2.findCirclesGrid(gray, size, flags=flags, blobDetector=detector)
            if ok:
                return centres.reshape(-1, 2).astype(float), np.arange(target.point_count)
        raise NotFound(f"no {size[0]}x{size[1]} {target.kind} grid found")
    return _find_charuco(gray, target)


def _relaxed_blob_detector(shape: tuple[int, int]):
    """OpenCV's blob detector for dots smaller or larger than its defaults allow."""
    import cv2

    params = cv2.SimpleBlobDetector_Params()
    params.minArea = 8
    params.maxArea = 0.05 * shape[0] * shape[1]
    params.minDistBetweenBlobs = 3
    return cv2.SimpleBlobDetector_create(params)


def charuco_board(target: Target):
    """OpenCV's board object for a charuco target (its frame: origin at the outer corner)."""
    import cv2

    dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, target.dictionary))
    return cv2.aruco.CharucoBoard(target.grid, target.spacing_mm, target.marker_mm, dictionary)


def _find_charuco(gray: np.ndarray, target: Target) -> tuple[np.ndarray, np.ndarray]:
    import cv2

    detector = cv2.aruco.CharucoDetector(charuco_board(target))
    corners, ids, _, marker_ids = detector.detectBoard(gray)
    markers = 0 if marker_ids is None else len(marker_ids)
    count = 0 if ids is None else len(ids)
    if count < MIN_CHARUCO_CORNERS:
        raise NotFound(f"charuco board: {markers} markers and {count} corners found, "
                       f"at least {MIN_CHARUCO_CORNERS} corners needed")
    points = corners.reshape(-1, 2).astype(float)
    centred = points - points.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    if s[1] < 0.05 * s[0]:
        raise NotFound(f"charuco board: the {count} corners found lie on one line")
    return points, ids.ravel().astype(int)


def _pixels_per_mm(points: np.ndarray, ids: np.ndarray, target: Target) -> np.ndarray:
    """Each point's local image scale (N,): px per mm of board to its nearest grid neighbour."""
    cols = target.pattern_size[0]
    board = target.object_points()[:, :2]
    index = {int(i): k for k, i in enumerate(ids)}
    scale = np.full(len(ids), np.inf)
    for k, i in enumerate(int(i) for i in ids):
        for j in (i + 1, i + cols):
            if j in index and (j == i + cols or (i + 1) % cols):
                ratio = np.linalg.norm(points[index[j]] - points[k]) / np.linalg.norm(
                    board[j] - board[i])
                scale[k] = min(scale[k], ratio)
                scale[index[j]] = min(scale[index[j]], ratio)
    return scale


def _refine(gray: np.ndarray, start: np.ndarray, ids: np.ndarray, target: Target) -> np.ndarray:
    import cv2

    scale = _pixels_per_mm(start, ids, target)
    spacing = scale.min() * target.spacing_mm
    if target.kind in ("circles", "acircles"):
        return _refine_dots(gray, start, scale * target.dot_diameter_mm)
    if target.kind == "charuco":
        clear = 0.5 * (target.spacing_mm - target.marker_mm) / target.spacing_mm
        half = max(2, int(0.8 * clear * spacing))
    else:
        half = int(min(max(2, 0.2 * spacing), 15))
    # cornerSubPix is biased by up to 0.1 px on sharp edges, by where the corner falls
    # within its pixel; smoothing first removes most of it (on rendered boards with known
    # corners: 0.058 px RMS unsmoothed, 0.019 px with sigma 1.6; on real photographs the
    # calibration RMS drops a little too). Only the board's surroundings are smoothed.
    sigma = float(np.clip(SMOOTHING_PER_SPACING * spacing, 0.8, 2.0))
    pad = half + int(3 * sigma) + 2
    (u0, v0), (u1, v1) = (np.floor(start.min(axis=0)).astype(int) - pad,
                          np.ceil(start.max(axis=0)).astype(int) + pad)
    u0, v0 = max(u0, 0), max(v0, 0)
    region = cv2.GaussianBlur(gray[v0:v1, u0:u1], (0, 0), sigma)
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 50, 0.001)
    corners = (start - [u0, v0]).astype(np.float32).reshape(-1, 1, 2)
    cv2.cornerSubPix(region, corners, (half, half), (-1, -1), criteria)
    return corners.reshape(-1, 2).astype(float) + [u0, v0]


def _refine_dots(gray: np.ndarray, start: np.ndarray, diameter_px: np.ndarray) -> np.ndarray:
    """Dot centres by the grey-level centroid of each dot's own dark blob.

    In a window somewhat larger than the dot, the blob is the dark connected region
    under the first estimate; its pixels, weighted by how dark they are, give the
    centre. A blob that reaches the window's edge (the dot runs into the board's
    edge, a shadow or the image border) keeps the first estimate.
    """
    import cv2

    height, width = gray.shape
    refined = start.copy()
    for k, (u, v) in enumerate(start):
        radius = max(3, int(math.ceil(0.8 * diameter_px[k])))
        cu, cv = int(round(u)), int(round(v))
        u0, v0 = cu - radius, cv - radius
        if u0 < 0 or v0 < 0 or cu + radius >= width or cv + radius >= height:
            continue
        window = gray[v0:cv + radius + 1, u0:cu + radius + 1]
        dark, light = np.percentile(window, 1), np.percentile(window, 99)
        if light - dark < 10:
            continue
        level = 0.5 * (float(dark) + float(light))
        mask = (window < level).astype(np.uint8)
        _, labels = cv2.connectedComponents(mask, connectivity=8)
        label = labels[radius, radius]
        if label == 0:
            continue
        blob = labels == label
        if blob[0].any() or blob[-1].any() or blob[:, 0].any() or blob[:, -1].any():
            continue
        blob = cv2.dilate(blob.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
        weight = np.clip((light - window.astype(float)) / (light - dark), 0, 1) * blob
        yy, xx = np.mgrid[v0:cv + radius + 1, u0:cu + radius + 1]
        total = weight.sum()
        refined[k] = ((weight * xx).sum() / total, (weight * yy).sum() / total)
    return refined


def _check(start: np.ndarray, refined: np.ndarray, ids: np.ndarray, target: Target,
           factor: int) -> None:
    """Reject results that a wrong refinement or a wrong grid would give."""
    spacing = _pixels_per_mm(refined, ids, target).min() * target.spacing_mm
    if spacing < 2.0:
        raise NotFound(f"points closer than 2 px ({spacing:.1f} px): the target is too small")
    moved = np.linalg.norm(refined - start, axis=1)
    if moved.max() > max(2.0 * factor, 0.3 * spacing):
        raise NotFound(f"refinement moved a point by {moved.max():.1f} px: unstable detection")
    if target.kind == "charuco":
        return
    cols, rows = target.pattern_size
    grid = refined.reshape(rows, cols, 2)
    if target.kind == "acircles":
        return
    for axis in (0, 1):
        g = grid if axis == 1 else grid.transpose(1, 0, 2)
        if g.shape[1] < 3:
            continue
        second = g[:, 2:] - 2 * g[:, 1:-1] + g[:, :-2]
        span = np.linalg.norm(g[:, 2:] - g[:, :-2], axis=2)
        bend = np.linalg.norm(second, axis=2) / np.maximum(span, 1e-9)
        if bend.max() > 0.3:
            raise NotFound("the grid found is irregular (a point is off its row): rejected")


def _turned_over(gray: np.ndarray, points: np.ndarray, target: Target) -> bool:
    """Whether OpenCV numbered the corners from the far end of the board.

    A chessboard of (columns + 1) x (rows + 1) squares with an odd sum of the two looks
    different turned by 180 degrees, but OpenCV may start from either end, and then two
    cameras (or two frames) disagree about which corner is which. rotvis numbers them so
    that the square diagonally before point 0 is black (as OpenCV's pattern generator
    prints it and the digital twin renders it): the inner squares whose corner indices
    add up to an even number are black. Boards that look the same turned over (an even
    sum) cannot be told apart this way and are left as found.
    """
    import cv2

    cols, rows = target.pattern_size
    if (cols + rows) % 2 == 0:
        return False
    board = target.object_points()[:, :2] / target.spacing_mm
    homography, _ = cv2.findHomography(board, points)
    if homography is None:
        return False
    i, j = np.meshgrid(np.arange(cols - 1), np.arange(rows - 1))
    centres = np.column_stack([i.ravel() + 0.5, j.ravel() + 0.5]).reshape(-1, 1, 2)
    uv = cv2.perspectiveTransform(centres, homography).reshape(-1, 2)
    u = np.clip(np.rint(uv[:, 0]).astype(int), 0, gray.shape[1] - 1)
    v = np.clip(np.rint(uv[:, 1]).astype(int), 0, gray.shape[0] - 1)
    values = gray[v, u].astype(float)
    black = (i.ravel() + j.ravel()) % 2 == 0
    return bool(values[black].mean() > values[~black].mean())


# --- files, cache and many images ------------------------------------------------------

def _decode(data: bytes, path: str) -> np.ndarray:
    import cv2

    if not data:
        raise NotFound("empty file")
    head = data[:8]
    if head.startswith(b"\xff\xd8") and not data.rstrip(b"\x00\r\n ").endswith(b"\xff\xd9"):
        raise NotFound("truncated JPEG file (no end marker)")
    if head.startswith(b"\x89PNG") and b"IEND" not in data[-16:]:
        raise NotFound("truncated PNG file (no IEND chunk)")
    image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise NotFound("not an image file that OpenCV can decode")
    return image


class DetectionCache:
    """Detections stored per image content and target, so a rerun skips the work.

    One small JSON file per (image bytes, target, detector version) in `folder`.
    """

    def __init__(self, folder: str | os.PathLike):
        self.folder = Path(folder)

    @staticmethod
    def default_folder() -> Path:
        """$ROTVIS_CACHE_DIR, else $XDG_CACHE_HOME/rotvis/detections, else ~/.cache/..."""
        if os.environ.get("ROTVIS_CACHE_DIR"):
            return Path(os.environ["ROTVIS_CACHE_DIR"])
        base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
        return Path(base) / "rotvis" / "detections"

    def _file(self, digest: str, target: Target) -> Path:
        return self.folder / f"{digest}-{target.key()}-v{DETECTOR_VERSION}.json"

    def get(self, digest: str, target: Target, image: str) -> Detection | None:
        try:
            doc = json.loads(self._file(digest, target).read_text())
        except (OSError, ValueError):
            return None
        return Detection(image=image, found=doc["found"], reason=doc["reason"],
                         image_size=tuple(doc["image_size"]),
                         points_px=np.array(doc["points_px"], float).reshape(-1, 2),
                         ids=np.array(doc["ids"], int), cached=True)

    def put(self, digest: str, target: Target, detection: Detection) -> None:
        doc = {"found": detection.found, "reason": detection.reason,
               "image_size": list(detection.image_size),
               "points_px": detection.points_px.tolist(), "ids": detection.ids.tolist()}
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            write_atomically(self._file(digest, target), json.dumps(doc))
        except OSError:
            pass  # a cache that cannot be written only costs time


def detect_file(path: str | os.PathLike, target: Target, cache_folder: str | None = None,
                label: str | None = None) -> Detection:
    """Detect `target` in one image file; never raises for a bad image, says why instead."""
    label = label or str(path)
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        return Detection(label, False, "file not found")
    except OSError as exc:
        return Detection(label, False, f"cannot read the file ({exc.strerror})")
    cache = DetectionCache(cache_folder) if cache_folder else None
    digest = hashlib.sha256(data).hexdigest()
    if cache and (hit := cache.get(digest, target, label)):
        return hit
    try:
        gray = _decode(data, label)
    except NotFound as exc:
        return Detection(label, False, str(exc))
    size = (gray.shape[1], gray.shape[0])
    try:
        points, ids = detect_target(gray, target)
        result = Detection(label, True, "", size, points, ids)
    except NotFound as exc:
        result = Detection(label, False, str(exc), size)
    if cache:
        cache.put(digest, target, result)
    return result


def _pool_context():
    """How to start the pool's processes. Forking is instant (0.75 s against 1.5 s with a
    fork server for 24 five-megapixel images) but only safe while this process runs no
    other thread; the desktop application runs jobs on worker threads, and then a fork
    server that has imported the detector starts them instead (spawn where there is none)."""
    import multiprocessing
    import threading

    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    if "forkserver" in methods:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(["core.detection"])
        return context
    return multiprocessing.get_context("spawn")


def detect_files(tasks: list[tuple[str, Target, str]], *, workers: int | None = None,
                 cache_folder: str | None = None, stage: str = "detecting") -> Job[list[Detection]]:
    """Detect in many images on a process pool; yields Progress, returns Detections in order.

    tasks: (file path, target, label) per image; the label names it in reports.
    workers: processes (default: every core); 1 runs in this process.
    """
    total = len(tasks)
    results: list[Detection | None] = [None] * total
    workers = workers or os.cpu_count() or 1
    yield Progress(stage, 0, total)
    if workers == 1 or total <= 1:
        for k, (path, target, label) in enumerate(tasks):
            results[k] = detect_file(path, target, cache_folder, label)
            yield Progress(stage, k + 1, total, label)
        return results
    # No cv2.setNumThreads in the workers: in a forked child it deadlocks when the parent
    # has used OpenCV's thread pool (seen with OpenCV 5.1); OpenCV itself copes with fork.
    with ProcessPoolExecutor(min(workers, total), mp_context=_pool_context()) as pool:
        futures = {pool.submit(detect_file, path, target, cache_folder, label): k
                   for k, (path, target, label) in enumerate(tasks)}
        try:
            for done, future in enumerate(as_completed(futures), start=1):
                k = futures[future]
                results[k] = future.result()
                yield Progress(stage, done, total, results[k].image)
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
    return results
