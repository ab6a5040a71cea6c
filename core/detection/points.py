"""Finding a target's points in one grey image, fast on large images, with sub-pixel
accuracy.

Strategy: find the target on a reduced copy (large images only; detection cost grows
with the pixel count, accuracy does not need it), then refine every point at full
resolution (corners as saddle points of the smoothed image, with fallbacks where that
is not clean, each corner with how well it was found: core.detection.refinement; dots
by a grey-level centroid), then check the result (points distinct, the grid locally
regular). If the reduced copy fails, the full image is tried before giving up, unless
a chessboard of another size is in view there, or, for a chessboard, the full image
shows too few saddle points for the board's corners (`_saddle_points`).
`NotFound` says why when the target is not found.

Images are uint8, or uint16 at a camera's full depth (core.detection.depth): OpenCV's
finders search its 8-bit copy (`finder_copy`), the refinement, the checks and the
no-board gates measure the full-depth image in 8-bit grey levels (`grey_levels`), so
that their thresholds mean the same at any depth.

Points are in pixels with the origin at the centre of the top-left pixel (OpenCV).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from functools import cached_property
from typing import NamedTuple

import numpy as np

from core.detection.depth import finder_copy, grey_levels
from core.detection.refinement import POOR_POINT_SCALE, refine_corners
from core.geometry.targets import Target
from core.messages import say

DETECTOR_VERSION = 13  # bump when a change alters detections, to invalidate caches
# OpenCV's sector-based chessboard finder (and the circle grid's clustering) draws from
# OpenCV's random generator, whose state every earlier draw in the thread moved: the same
# image gave a board in 2 of 5 looks one after the other, and a symmetric board of the
# trinocular ECoCheck photographs its corners numbered from either end, by what the
# process had detected before. detect_target seeds it with this for every image. Which
# hard view a seed finds is luck, the same every time: seeds 1 and 2 find the 320 views
# of 364 images (BoofCV-Data's 90 trinocular photographs, 17 sets of the twin with glare
# and the other photographic effects, 24 photographs of ../shared/data) that runs
# without a seed found, seed 0 one fewer
OPENCV_SEED = 1
DETECT_LONG_SIDE_PX = 1000  # the reduced copy's long side, roughly
LIVE_LONG_SIDE_PX = 640  # the live view's reduced copy
MIN_CHARUCO_CORNERS = 6
SMOOTHING_PER_SPACING = 0.06  # Gaussian sigma before corner refinement, per px of square
# A circle grid is searched among at most this many blobs a dot, and this many more: the
# photographs of ../shared/data give at most 1.4 a dot (the relaxed detector on the sony
# asymmetric grid), a noise image 10439 on 1224 x 1025 px, over which OpenCV's grid search
# did not end in minutes
MOST_BLOBS_PER_POINT, MOST_BLOBS_BESIDE = 10, 100
# The blob detectors themselves take 3 s (OpenCV's defaults) and 15 s (rotvis's relaxed
# one) on that noise image, where counting the dark specks at a few thresholds takes
# 0.1 s: a grid is not looked for where the specks are more than this many times the
# blobs allowed (the noise image: 9866 specks, 18 times the bound of a 4x11 grid; the
# photographs and the twin's circle grids: 290 at most, half of it)
MOST_SPECKS_PER_BLOB_ALLOWED = 4
SPECK_THRESHOLDS = (60, 100, 140, 180)  # grey levels, within the blob detectors' 50 to 220
# A chessboard's full-resolution search needs, in the full image, at least this fraction
# of its inner corners as saddle points standing out from the image's noise
# (`_saddle_points`): every corner must be in view for OpenCV's finders, and a
# highlight can wash out a few of them
LEAST_SADDLES_PER_CORNER = 0.5
SMALLEST_CHESSBOARD_CORNERS = 9  # 3 x 3, the least the sector-based finder looks for
SADDLE_SIGMA_PX = 1.0  # the Gaussian scale of the saddle strength, full-resolution px
# A saddle stands out when its strength is above this many grey levels (a black image's
# is 0) and this many times the image's median strength: on white noise of any level
# (noise of 0 to 255, a lens cap of 2 or 8 grey levels, at 1224 x 1025 to 4000 x 3000
# px) the half-way one of 54 or 88 strongest saddles is 8.8 to 10.0 times the median;
# on the twin's 9x6 boards spanning 2.5 % and 3.5 % of a 4000 x 3000 image, which the
# reduced copy misses and the full image shows, 15.5 times and more (sensor noise of 20 grey
# levels on a contrast of 100, as PNG and JPEG of quality 80) and 1.58 grey levels and
# more (a contrast of 10)
SADDLE_FLOOR, SADDLE_OVER_MEDIAN = 0.5, 12.0
# A saddle point counts when it is a saddle as a chessboard's corner is, not a point on
# a strong edge (where one curvature of the image is nearly 0): its saddleness
# -2 l1 l2 / (l1^2 + l2^2) (l1, l2 the Hessian's eigenvalues; 1 where they are opposite,
# as at a corner of square angles, 0 on a straight edge) at least this, the smaller
# curvature at least 0.15 times the larger. At the corners of 124 photographs (those of
# ../shared/data and the 90 of BoofCV-Data's trinocular ECoCheck set) a tenth of each
# view's corners are under 0.61 at most (one corner of 117 at 0.14); on the twin's
# renders (with glare, JPEG, defocus, motion blur, rough edges) 98 % of a view's corners
# and more are over it. A board seen from behind, blank paper, shows 4 (its corners) of
# the 778 to 2386 points that its edges made stand out, nearly edge-on 7 to 20 of 301 to
# 1925, at 1224 x 1025 and 4000 x 3000 px
SADDLENESS = 0.3
# A corner the sector-based finder's look shows is at a saddle point within this (the
# look's corners on a copy at half size, the saddle points' own pixel)
CORNER_AT_SADDLE_PX = 3.0
# Half-way between an asymmetric grid's neighbouring dots the image is paper, at least
# this far from the dots' grey to the paper's (`_paper_between_dots`); a chessboard's
# squares, which lie as such dots, give a half there
PAPER_BETWEEN_DOTS = 0.75


class NotFound(Exception):
    """The target is not in the image; `reason` says what failed (a sentence of `say`'s)."""

    @property
    def reason(self) -> str:
        return self.args[0] if self.args else ""


class OtherBoard(NotFound):
    """A chessboard of more corners than the target's is in view, seen on the reduced
    copy: the search at full resolution would see it too (in seconds: 3.5 s for the
    sector-based finder alone on 4000 x 3000 px), so it is not made."""


class FoundPoints(NamedTuple):
    """A target's points in one image: `points_px` (N, 2), their `ids` (N,) into
    target.object_points(), and `sigma_scale` (N,): each point's position error over
    that of a cleanly found point of its image (1 for those, more for a corner the
    refinement found less well: core.detection.refinement)."""

    points_px: np.ndarray
    ids: np.ndarray
    sigma_scale: np.ndarray


def detect_target(gray: np.ndarray, target: Target) -> FoundPoints:
    """`target`'s points in a greyscale image (uint8 or uint16); raise NotFound.

    Where the reduced copy shows no target, the full image is searched, unless it shows
    a chessboard of more corners than the target's (`OtherBoard`) or, for a chessboard,
    the full image has too few saddle points for its corners (`_saddle_points`: the
    search there, for a board whose squares are too small in the reduced copy, takes 3
    to 4.5 CPU s at 4000 x 3000 px on an image without one); a chessboard is then
    searched for in the part of the image that holds those saddle points where that is
    small (`_part_around`: a board of squares of 14 px, 0.2 % of a 4000 x 3000 image,
    was searched for 3.3 s, over the whole image). A chessboard's
    finders are tried the quickest first (`_chessboard_corners`); where the check
    refuses one's corners (a grid found irregular after refinement), the next one's are
    refined instead. OpenCV's random generator is seeded first (`OPENCV_SEED`), so that
    the result depends on the image alone."""
    import cv2

    cv2.setRNGSeed(OPENCV_SEED)
    height, width = gray.shape
    factor = max(1, round(max(width, height) / DETECT_LONG_SIDE_PX))
    attempts = [factor, 1] if factor > 1 else [1]
    failure = ""
    for f in attempts:
        saddles_shown = f == 1 < factor and target.kind == "chessboard"
        part = (slice(0, height), slice(0, width))
        if saddles_shown:
            saddles = _saddle_points(gray, target.point_count)
            if len(saddles) < LEAST_SADDLES_PER_CORNER * target.point_count:
                break  # nothing at full resolution that could be the board's corners
            part = _part_around(saddles, target, gray.shape)
        small = finder_copy(gray[part] if f == 1 else cv2.resize(
            gray, (width // f, height // f), interpolation=cv2.INTER_AREA))
        offset = np.array([part[1].start, part[0].start], float)
        found = _found(small, target, saddles_shown)
        try:
            points, ids = next(found)
        except OtherBoard:
            raise
        except NotFound as exc:
            failure = exc.reason
            continue
        while True:
            # pixel centres of the reduced copy (or of the part searched), in full px
            start = (points + 0.5) * f - 0.5 + offset
            try:
                refined, scale = _refine(gray, start, ids, target, f)
                _check(gray, refined, ids, target, scale)
                break
            except NotFound as refused:
                try:
                    points, ids = next(found)
                except (StopIteration, NotFound):
                    raise refused from None
        if target.kind == "chessboard" and _turned_over(gray, refined, target):
            # the same corners, numbered from the other end
            refined, scale = refined[::-1].copy(), scale[::-1].copy()
        return FoundPoints(refined, ids, scale)
    raise NotFound(failure)


def _part_around(points: np.ndarray, target: Target, shape: tuple[int, int]
                 ) -> tuple[slice, slice]:
    """The part (rows, columns) of an image of `shape` that holds the saddle points
    `points` (K, 2) px, with a margin of three times the longer side of their box over
    the board's fewer corners along a side, less one (at least three of the board's
    largest squares there: its corners' grid, the squares and paper beyond, and a row or
    column of corners that a highlight spoils); the whole image where that part would be
    more than a quarter of it (saddle points all over: clutter, a scene)."""
    height, width = shape
    (u0, v0), (u1, v1) = points.min(axis=0), points.max(axis=0)
    margin = 3 * max(u1 - u0, v1 - v0) / max(1, min(target.pattern_size) - 1)
    columns = slice(max(0, int(u0 - margin)), min(width, int(np.ceil(u1 + margin)) + 1))
    rows = slice(max(0, int(v0 - margin)), min(height, int(np.ceil(v1 + margin)) + 1))
    if (rows.stop - rows.start) * (columns.stop - columns.start) > 0.25 * height * width:
        return slice(0, height), slice(0, width)
    return rows, columns


def _saddle_points(gray: np.ndarray, corners: int) -> np.ndarray:
    """The saddle points (K, 2) px (x, y) of `gray` that stand out from its noise; none
    where fewer points are strong enough to be one than LEAST_SADDLES_PER_CORNER x
    `corners`, the least a chessboard of `corners` inner corners in view gives: where
    there are fewer, no finder can find one (at 4000 x 3000 px this takes 0.07 to 0.09
    CPU s, the full-resolution search 3 to 4 s on a black image or a lens cap). Its
    steps work in place and it stops where too few points are strong enough (at 4000 x
    3000 px it took 0.11 to 0.35 s when each step made a new array of 48 MB).

    A saddle's strength is sigma^2 sqrt(-det H) of the image smoothed by a Gaussian of
    SADDLE_SIGMA_PX (H its Hessian, px^-2): grey levels, 1/pi of the contrast for an
    ideal chessboard corner whatever sigma; a saddle point is a local maximum of it over
    5 x 5 px whose saddleness is at least SADDLENESS (the strong edges of a board seen
    from behind or edge-on made many stand out). The median strength is taken over every
    4th pixel of every 4th row."""
    import cv2

    smooth = grey_levels(gray)
    cv2.GaussianBlur(smooth, (0, 0), SADDLE_SIGMA_PX, dst=smooth)
    gxx = cv2.Sobel(smooth, cv2.CV_32F, 2, 0, ksize=3, scale=0.25)
    gyy = cv2.Sobel(smooth, cv2.CV_32F, 0, 2, ksize=3, scale=0.25)
    squared = cv2.Sobel(smooth, cv2.CV_32F, 1, 1, ksize=3, scale=0.25)  # gxy, to begin
    # -det H, (strength / sigma^2)^2: compared squared, with no square root to take; in
    # place (at 4000 x 3000 px each new array is 48 MB of memory to fault in)
    cv2.multiply(squared, squared, dst=squared)
    cv2.subtract(squared, cv2.multiply(gxx, gyy, dst=smooth), dst=squared)
    cv2.max(squared, 0.0, dst=squared)
    noise = math.sqrt(float(np.median(squared[::4, ::4])))  # a 16th of the pixels
    least = max(SADDLE_FLOOR, SADDLE_OVER_MEDIAN * noise * SADDLE_SIGMA_PX ** 2)
    least_squared = (least / SADDLE_SIGMA_PX ** 2) ** 2
    strong = squared >= least_squared
    least_count = LEAST_SADDLES_PER_CORNER * corners
    if np.count_nonzero(strong) < least_count:
        return np.zeros((0, 2))  # too few strong points, so too few saddle points
    rows, columns = np.nonzero(strong & (squared == cv2.dilate(squared, np.ones((5, 5),
                                                                                np.uint8))))
    # -2 l1 l2 / (l1^2 + l2^2) = 2 (-det H) / (trace H^2 + 2 (-det H)), in px^-4
    minus_det, trace = squared[rows, columns], gxx[rows, columns] + gyy[rows, columns]
    saddle = 2 * minus_det >= SADDLENESS * (trace * trace + 2 * minus_det)
    return np.column_stack([columns[saddle], rows[saddle]]).astype(float)


def detect_live(gray: np.ndarray, target: Target) -> tuple[np.ndarray, np.ndarray]:
    """Where `target`'s points roughly are (N, 2) px in the full image (uint8 or uint16),
    and their ids, for a live view: on a copy reduced to about LIVE_LONG_SIDE_PX with the
    quick searches only and no refinement, so a frame without the target costs little;
    raise NotFound. The points are good to a pixel or two: detect_target measures."""
    import cv2

    height, width = gray.shape
    factor = max(1, round(max(width, height) / LIVE_LONG_SIDE_PX))
    small = finder_copy(gray if factor == 1 else cv2.resize(
        gray, (width // factor, height // factor), interpolation=cv2.INTER_AREA))
    points, ids = _find(small, target, thorough=False)
    return (points + 0.5) * factor - 0.5, ids


def _find(gray: np.ndarray, target: Target,
          thorough: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The points on `gray` (8 bits: `finder_copy`) by OpenCV's finders; `thorough` tries
    the slower ones too."""
    import cv2

    size = target.pattern_size
    if target.kind == "chessboard":
        return next(_chessboard_corners(gray, target, thorough)), np.arange(target.point_count)
    if target.kind in ("circles", "acircles"):
        grid = cv2.CALIB_CB_SYMMETRIC_GRID if target.kind == "circles" else \
            cv2.CALIB_CB_ASYMMETRIC_GRID
        most_blobs = MOST_BLOBS_PER_POINT * target.point_count + MOST_BLOBS_BESIDE
        detectors = (cv2.SimpleBlobDetector_create(), _relaxed_blob_detector(gray.shape))
        if _more_dark_specks(gray, MOST_SPECKS_PER_BLOB_ALLOWED * most_blobs):
            detectors = ()  # noise: even the blob detectors would take seconds
        for detector in detectors if thorough else detectors[:1]:
            blobs = len(detector.detect(gray))
            if blobs > most_blobs:
                continue  # noise or clutter: the grid search over them would take minutes
            if blobs < target.point_count:
                continue  # the grid search looks among these blobs: fewer than its dots
            for flags in (grid, grid | cv2.CALIB_CB_CLUSTERING) if thorough else (grid,):
                ok, centres = cv2.findCirclesGrid(gray, size, flags=flags, blobDetector=detector)
                if ok:
                    return centres.reshape(-1, 2).astype(float), np.arange(target.point_count)
        raise NotFound(say("no {size} {kind} grid found", size=f"{size[0]}x{size[1]}",
                           kind=target.kind))
    return _find_charuco(gray, target)


def _found(gray: np.ndarray, target: Target, saddles_shown: bool = False
           ) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """The points and ids on `gray` by each of OpenCV's finders that finds them, the
    quickest first (a chessboard's: `_chessboard_corners`, `saddles_shown` as there;
    another target's one finder, `_find`); NotFound when none does."""
    if target.kind == "chessboard":
        ids = np.arange(target.point_count)
        for corners in _chessboard_corners(gray, target, True, saddles_shown):
            yield corners, ids
    else:
        yield _find(gray, target)


def _chessboard_corners(gray: np.ndarray, target: Target, thorough: bool,
                        saddles_shown: bool = False) -> Iterator[np.ndarray]:
    """The chessboard's corners (N, 2) px by OpenCV's finders, the quickest first, each
    finder's in turn as the caller asks for more; NotFound when none finds them.
    `saddles_shown`: `gray` is known to show enough saddle points for the board's
    corners (`_saddle_points`, which the quick test then does not count again:
    at 4000 x 3000 px 0.07 to 0.09 CPU s an image).

    OpenCV's classic finder on plain thresholds, behind its quick test (FAST_CHECK, the
    test checkChessboard makes), decides most images: it finds the board, or its quick
    test sees none, in milliseconds (on the twin's 1280 x 1024 renders 15 ms, where its
    adaptive thresholds took 19 ms more to find the same corners again, which the
    refinement then moves to the same saddles). Only when it fails on an image where a
    chessboard may be, or its corners are refused (`detect_target`), do the slower ones
    run. Its corners are not taken for a board that looks the same turned over, whose
    corners are numbered as found (`_turned_over`): on plain thresholds OpenCV may
    start from the other end than with the adaptive ones its users take (the ECoCheck
    photographs of ../shared/data, 9x13), and rotvis numbers them as those users do; it
    then only says that the board has the declared size.
    The classic finder with adaptive thresholds takes 7 s on a 1.2-megapixel image when
    a chessboard of another size is in view (its search over the squares explodes; a
    declared 9x6 board that was 11x8 took minutes for a set), so it runs only once the
    chessboard in view has the declared size or fewer corners: a part of the board,
    broken up by glare or code dots, which the searches after the plain one then often
    find whole (11 of the 22 such frames of the 90 of a trinocular ECoCheck set), the
    sector-based ones first (see the searches below). The sector-based finder's look
    for a chessboard of any size says so (`_chessboard_in_view`, at half size first: at
    1280 x 1024 px 70 ms, against 0.26 s on the whole image, on the images of an axes
    sweep whose camera sees the board from behind or nearly edge-on, 79 of the 134 of a
    sequence, 30 s of its detection then; the board's blank back is now decided by the
    saddle count alone). A
    chessboard of more corners gives NotFound saying its size. On noise or clutter
    without a board both classic searches explode too (42 s on a 1224 x 1025 noise
    image; their FAST_CHECK lets noise through): the adaptive one runs only where
    OpenCV's quick test (which passes on every photograph of ../shared/data that rotvis
    finds) or the sector-based finder sees a chessboard, and NotFound comes otherwise.
    """
    import cv2

    size = target.pattern_size
    missing = say("no {size} chessboard found", size=f"{size[0]}x{size[1]}")
    image = _Searched(gray)
    in_view = _quick_test(image, size, saddles_shown)
    if in_view is None:
        raise NotFound(missing)
    plain = offered = False
    if in_view:  # FAST_CHECK would pass: it falls back on this test when its own fails
        plain, corners = cv2.findChessboardCorners(gray, size, flags=0)
        offered = plain and _told_apart_turned_over(target)
        if offered:
            yield corners.reshape(-1, 2).astype(float)
    if thorough and not plain:
        layout = _chessboard_in_view(image, size)
        seen = layout is not None
        if seen and sorted(layout) != sorted(size):
            a, b = sorted(layout, reverse=size[0] >= size[1])
            missing = say("no {size} chessboard found: the one in view shows {seen} "
                          "inner corners (check the target's grid, or whether the "
                          "board is whole in view)", size=f"{size[0]}x{size[1]}",
                          seen=f"{a}x{b}")
            if _more_corners(layout, size):
                raise OtherBoard(missing)  # the classic search would explode
        in_view = in_view or seen
    if not in_view:
        raise NotFound(missing)
    # The adaptive classic search; where thorough, the sector-based finder on the image
    # normalized (its histogram equalized), then as it is, where a highlight spoils the
    # normalization (2 of 15 twin views with one highlight of 12 px at 200 grey levels are
    # found only so, by no classic search). Where the plain search failed, both
    # sector-based searches go before the adaptive one: they find every board there that
    # it finds (of 364 images, BoofCV-Data's 90 trinocular photographs, 17 twin sets with
    # glare and other effects and 24 photographs of ../shared/data, the plain search
    # misses 104: the adaptive one finds 11 of them, the sector-based ones those and 49
    # more), and cost less where it fails or explodes (twin views at 640 x 512 with glare:
    # 0.03 to 0.12 s against 0.3 to 0.4 s; a view at 1224 x 1025 whose highlight breaks
    # the board up, 0.9 s in all, where the adaptive search before the plain sector-based
    # one made it 4.0 s). It is kept for the boards only it finds (shading and highlights
    # together: tests/test_detection.py). Where the plain search found a board that
    # looks the same turned over, the adaptive one numbers its corners first.
    adaptive = (cv2.findChessboardCorners, cv2.CALIB_CB_FAST_CHECK
                | cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE)
    normalized = (cv2.findChessboardCornersSB, cv2.CALIB_CB_NORMALIZE_IMAGE)
    searches = [adaptive]
    if thorough:
        searches = ([adaptive, normalized, (cv2.findChessboardCornersSB, 0)] if plain else
                    [normalized, (cv2.findChessboardCornersSB, 0), adaptive])
    for search, flags in searches:
        ok, corners = search(gray, size, flags=flags)
        if ok:
            break
    if ok:
        yield corners.reshape(-1, 2).astype(float)
    elif not offered:
        raise NotFound(missing)


class _Searched:
    """An image the chessboard searches look at (8 bits: `finder_copy`) and what they
    derive from it, each made once: its copy at half size, and its saddle points for a
    chessboard of any size (`_saddle_points`, 3 x 3 corners), which the quick test counts
    and the sector-based finder's look checks its boards against."""

    def __init__(self, gray: np.ndarray):
        self.gray = gray

    @cached_property
    def half(self) -> np.ndarray:
        return _half_size(self.gray)

    @cached_property
    def saddles(self) -> np.ndarray:
        return _saddle_points(self.gray, SMALLEST_CHESSBOARD_CORNERS)


def _quick_test(image: _Searched, size: tuple[int, int], saddles_shown: bool = False
                ) -> bool | None:
    """Whether OpenCV's quick test (checkChessboard, the test FAST_CHECK falls back on)
    sees a chessboard of `size` inner corners, on the image's copy at half size first
    and on the image itself only where it sees none there; None where the image has too
    few saddle points for a chessboard of any size (`_Searched.saddles`):
    then no finder can find one, and none need look (not counted where `saddles_shown`).

    The test costs as much as the classic finder after it, and a quarter of that on the
    half copy (on the twin's 1224 x 1025 renders 9.5 ms against 2.4 ms). Where it passes
    on the half copy it passes on the full one too (every image measured: the 47
    chessboard photographs of ../shared/data, the 194 of the twin's rig-and-axes set and
    the no-board scenes of benchmarks/detection_speed.py); it fails there on small
    squares (12 of those 194), which the test on the image then decides as before. The
    saddle count (7 to 19 ms at 1224 x 1025) before that test and the sector-based finder's
    look for a chessboard of any size (together 0.1 s there) decides noise, a black
    image or a lens cap; the saddle count alone a board seen from behind (blank paper,
    whose edges' points are not saddles)."""
    import cv2

    if min(image.gray.shape) >= 2 and cv2.checkChessboard(image.half, size):
        return True
    if not saddles_shown and len(image.saddles) < (LEAST_SADDLES_PER_CORNER
                                                   * SMALLEST_CHESSBOARD_CORNERS):
        return None
    return bool(cv2.checkChessboard(image.gray, size))


def _chessboard_in_view(image: _Searched, size: tuple[int, int]) -> tuple[int, int] | None:
    """The rows and columns of inner corners of a chessboard of any size in view, by the
    sector-based finder's look for one (of 3 x 3 corners and more), None where it sees
    none: on the copy at half size where the image is larger than DETECT_LONG_SIDE_PX,
    and there on the image again where the copy shows one of fewer corners than `size`.
    A board the look shows is taken only where at least half its corners are saddle
    points of the image (`_at_saddle_points`): on a board seen nearly edge-on the look at half size
    showed a 3 x 3 one spread over the grey background beside the sliver, none of whose
    corners is a saddle point, and then the look at the whole image took 0.18 s (before
    it, the slower finders had run on it for half a second); on 96 photographs where the
    look shows a board, 78 % of its corners and more are saddle points."""
    import cv2

    def look(gray: np.ndarray, scale: int) -> tuple[int, int] | None:
        seen, corners, layout = cv2.findChessboardCornersSBWithMeta(
            gray, (3, 3), flags=cv2.CALIB_CB_NORMALIZE_IMAGE | cv2.CALIB_CB_LARGER)
        if not seen or not _at_saddle_points(image.saddles,
                                             (corners.reshape(-1, 2) + 0.5) * scale - 0.5):
            return None
        return layout.shape

    if max(image.gray.shape) > DETECT_LONG_SIDE_PX:
        layout = look(image.half, 2)
        if layout is None or sorted(layout) == sorted(size) or _more_corners(layout, size):
            return layout
    return look(image.gray, 1)


def _at_saddle_points(saddles: np.ndarray, corners: np.ndarray) -> bool:
    """Whether at least half of `corners` (K, 2) px lie within CORNER_AT_SADDLE_PX of one
    of the image's `saddles` (M, 2) px."""
    low, high = corners.min(axis=0) - CORNER_AT_SADDLE_PX, corners.max(axis=0) + \
        CORNER_AT_SADDLE_PX
    saddles = saddles[np.all((saddles >= low) & (saddles <= high), axis=1)]  # the others
    # are further than that from every corner (a scene's thousands: K x M distances)
    if not len(saddles):
        return False
    nearest = np.min(np.linalg.norm(corners[:, None, :] - saddles[None, :, :], axis=2), axis=1)
    return bool(np.mean(nearest <= CORNER_AT_SADDLE_PX) >= 0.5)


def _more_corners(layout: tuple[int, int], size: tuple[int, int]) -> bool:
    """Whether a chessboard of `layout` inner corners has more along either side than one
    of `size`, however the two are turned."""
    return any(np.greater(sorted(layout), sorted(size)))


def _half_size(gray: np.ndarray) -> np.ndarray:
    """`gray` (at least 2 x 2 px) reduced to half its width and height, by pixel area."""
    import cv2

    height, width = gray.shape
    return cv2.resize(gray, (width // 2, height // 2), interpolation=cv2.INTER_AREA)


def _more_dark_specks(gray: np.ndarray, bound: int) -> bool:
    """Whether there are more than `bound` dark specks (connected regions of 8 px or
    more, up to a twentieth of the image, as the relaxed blob detector allows) at any of
    SPECK_THRESHOLDS: a quick stand-in for how many blobs the detectors would weigh (they
    keep the specks that repeat over their thresholds). The first threshold that shows
    more decides (on noise the first: a labelling of 4000 x 3000 px costs 0.1 s), and a
    threshold under which nothing or everything is dark (a black image) shows none."""
    import cv2

    for level in SPECK_THRESHOLDS:
        _, dark = cv2.threshold(gray, level, 255, cv2.THRESH_BINARY_INV)
        if not 8 <= cv2.countNonZero(dark) < gray.size:
            continue  # too little dark for a speck, or all of it dark: no speck to label
        areas = cv2.connectedComponentsWithStats(dark, connectivity=8)[2][1:,
                                                                          cv2.CC_STAT_AREA]
        if np.count_nonzero((areas >= 8) & (areas <= 0.05 * gray.size)) > bound:
            return True
    return False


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
        raise NotFound(say("charuco board: {markers} markers and {count} corners found, at "
                           "least {least} corners needed", markers=markers, count=count,
                           least=MIN_CHARUCO_CORNERS))
    points = corners.reshape(-1, 2).astype(float)
    centred = points - points.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    if s[1] < 0.05 * s[0]:
        raise NotFound(say("charuco board: the {count} corners found lie on one line",
                           count=count))
    return points, ids.ravel().astype(int)


def _pixels_per_mm(points: np.ndarray, ids: np.ndarray, target: Target) -> np.ndarray:
    """Each point's local image scale (N,): px per mm of board to its nearest grid neighbour."""
    cols = target.pattern_size[0]
    board = target.object_points()[:, :2]
    position = np.full(target.point_count, -1)
    position[ids] = np.arange(len(ids))
    scale = np.full(len(ids), np.inf)
    for step in (1, cols):  # the next point in its row, and in its column
        first = ids[ids + step < target.point_count]
        if step == 1:
            first = first[(first + 1) % cols != 0]
        second = first + step
        both = position[second] >= 0
        first, second = first[both], second[both]
        a, b = position[first], position[second]
        ratio = (np.linalg.norm(points[b] - points[a], axis=1)
                 / np.linalg.norm(board[second] - board[first], axis=1))
        np.minimum.at(scale, a, ratio)
        np.minimum.at(scale, b, ratio)
    return scale


def _refine(gray: np.ndarray, start: np.ndarray, ids: np.ndarray, target: Target,
            factor: int) -> tuple[np.ndarray, np.ndarray]:
    """The points refined at full resolution from `start` (N, 2) px, found on a copy
    reduced `factor` times, and each one's sigma scale (N,) (`FoundPoints`)."""
    scale = _pixels_per_mm(start, ids, target)
    spacing = scale.min() * target.spacing_mm
    if target.kind in ("circles", "acircles"):
        return _refine_dots(gray, start, scale * target.dot_diameter_mm), np.ones(len(start))
    if target.kind == "charuco":
        clear = 0.5 * (target.spacing_mm - target.marker_mm) / target.spacing_mm
        half = max(2, int(0.8 * clear * spacing))
    else:
        half = int(min(max(2, 0.2 * spacing), 15))
    sigma = float(np.clip(SMOOTHING_PER_SPACING * spacing, 0.8, 2.0))
    most_move = max(2.0 * factor, 0.3 * spacing)  # how far the finder's corners can be off
    refined = refine_corners(gray, start, half, sigma, spacing, most_move)
    return refined.points_px, refined.sigma_scale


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
        window = grey_levels(gray[v0:cv + radius + 1, u0:cu + radius + 1], float)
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
        weight = np.clip((light - window) / (light - dark), 0, 1) * blob
        yy, xx = np.mgrid[v0:cv + radius + 1, u0:cu + radius + 1]
        total = weight.sum()
        refined[k] = ((weight * xx).sum() / total, (weight * yy).sum() / total)
    return refined


def _check(gray: np.ndarray, refined: np.ndarray, ids: np.ndarray, target: Target,
           sigma_scale: np.ndarray) -> None:
    """Reject results that a wrong grid would give (the refinement moves no corner
    further than the finder can be off: core.detection.refinement). A row is judged
    straight by its well found corners: one under a highlight may be off its row by
    pixels, and its sigma scale says so (the solvers trust it that much less).

    A chessboard declared a row or column larger than it is can be found all the same:
    OpenCV's classic finder then takes the board's border for its last row, whose
    "corners" are where a black square meets the white margin, not where two edges
    cross; when every corner of an outer row of the grid is found poorly so, the size
    in view is said (a board of 11x8 inner corners declared 12x8 was kept, one column of
    its corners of sigma scales 590 to 730). An asymmetric circle grid is refused where
    its dots touch their neighbours (`_paper_between_dots`): a chessboard's squares."""
    spacing = _pixels_per_mm(refined, ids, target).min() * target.spacing_mm
    if spacing < 2.0:
        raise NotFound(say("points closer than 2 px ({spacing_px:.1f} px): the target is too "
                           "small", spacing_px=float(spacing)))
    if target.kind == "charuco":
        return
    cols, rows = target.pattern_size
    grid = refined.reshape(rows, cols, 2)
    well = (sigma_scale <= POOR_POINT_SCALE).reshape(rows, cols)
    if target.kind == "acircles":
        if not _paper_between_dots(gray, refined, target):
            raise NotFound(say("the dots found touch their neighbours, as a chessboard's "
                               "squares do: rejected"))
        return
    if target.kind == "chessboard":
        for edge, smaller in ((well[0], (cols, rows - 1)), (well[-1], (cols, rows - 1)),
                              (well[:, 0], (cols - 1, rows)), (well[:, -1], (cols - 1, rows))):
            if not edge.any():
                raise NotFound(say(
                    "no {size} chessboard found: the corners along one edge of the grid "
                    "found are where the board's border meets its squares; the board in "
                    "view has {seen} inner corners (check the target's grid)",
                    size=f"{cols}x{rows}", seen=f"{smaller[0]}x{smaller[1]}"))
    for axis in (0, 1):
        g, w = (grid, well) if axis == 1 else (grid.transpose(1, 0, 2), well.T)
        if g.shape[1] < 3:
            continue
        second = g[:, 2:] - 2 * g[:, 1:-1] + g[:, :-2]
        span = np.linalg.norm(g[:, 2:] - g[:, :-2], axis=2)
        bend = np.linalg.norm(second, axis=2) / np.maximum(span, 1e-9)
        judged = w[:, 2:] & w[:, 1:-1] & w[:, :-2]
        if np.any(bend[judged] > 0.3):
            raise NotFound(say("the grid found is irregular (a point is off its row): rejected"))


def _paper_between_dots(gray: np.ndarray, points: np.ndarray, target: Target) -> bool:
    """Whether the image half-way between neighbouring dots of an asymmetric grid is
    paper: in the median over the neighbours, at least PAPER_BETWEEN_DOTS of the way
    from the dots' grey to the paper's (the 95th percentile about the grid). A
    chessboard's black squares lie as such a grid's dots do, but touch their diagonal
    neighbours at a corner, half-way between their centres, where the grey is half-way
    too (an 11x8 chessboard at 4000 x 3000 px was found as a 4x11 asymmetric grid);
    between a printed grid's dots (of a diameter up to the spacing) there is paper."""
    board = target.object_points()[:, :2]
    apart = np.linalg.norm(board[:, None] - board[None], axis=2)
    np.fill_diagonal(apart, np.inf)
    first, second = np.nonzero(np.triu(apart <= 1.01 * apart.min()))
    height, width = gray.shape

    def grey_at(uv: np.ndarray) -> np.ndarray:
        u = np.clip(np.rint(uv[:, 0]).astype(int), 0, width - 1)
        v = np.clip(np.rint(uv[:, 1]).astype(int), 0, height - 1)
        return grey_levels(gray[v, u])

    (u0, v0), (u1, v1) = (np.floor(points.min(axis=0)).astype(int),
                          np.ceil(points.max(axis=0)).astype(int) + 1)
    about = grey_levels(gray[max(v0, 0):max(v1, 1), max(u0, 0):max(u1, 1)])
    dark, paper = float(np.median(grey_at(points))), float(np.percentile(about, 95))
    if paper - dark <= 0:
        return False
    between = grey_at(0.5 * (points[first] + points[second]))
    return float(np.median((between - dark) / (paper - dark))) >= PAPER_BETWEEN_DOTS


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

    if not _told_apart_turned_over(target):
        return False
    cols, rows = target.pattern_size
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


def _told_apart_turned_over(target: Target) -> bool:
    """Whether the chessboard looks different turned by 180 degrees: (columns + 1) x
    (rows + 1) squares with an odd sum of the two, that is an odd sum of its inner
    corners' columns and rows."""
    cols, rows = target.pattern_size
    return (cols + rows) % 2 == 1
