"""Rendering of planar calibration targets as a simulated camera sees them.

A `Renderer` belongs to one camera. Its constructor traces every sub-pixel sample back
through the lens: the distorted ray of the sample is turned into an ideal normalized
direction (x, y, 1) in the camera frame with `CameraModel.normalized`, which inverts
OpenCV's distortion model to 1e-9 px, so a rendered image carries exactly the
distortion the model describes. `Renderer.render` intersects those rays with the board
plane of a pose (for ideal rays a plane projective map of normalized coordinates, so
nothing is approximated), shades the pattern at the board points and averages the
samples of each pixel.

Anti-aliasing works at two levels. Each sample stands for its sub-pixel cell: it
evaluates the pattern box-filtered over the cell's footprint on the board, i.e. a
linear ramp across every edge, the footprint being measured from the board
coordinates of the neighbouring samples. The samples, blurred by the optics where
asked, are then averaged over each pixel.
A pixel's grey level is thus a continuous function of where edges pass through it, and
detected corners and edges do not snap to the sample grid.

Units and frames: board coordinates in mm in the board frame of `core.geometry.targets`
(x along a row of points, y down the rows, z = x × y away from a camera that sees the
face); poses map board to camera, x_cam = R @ x_board + t; pixels have their origin
at the centre of the top-left pixel (OpenCV), so pixel (u, v) covers
[u - 0.5, u + 0.5] x [v - 0.5, v + 0.5]; grey levels are 0..255.
"""

from __future__ import annotations

import hashlib
import os
from functools import lru_cache
from pathlib import Path
from typing import Protocol

import cv2
import numpy as np

import core.geometry.camera
from core.files import write_with
from core.geometry.camera import CameraModel
from core.geometry.targets import Target
from core.twin.photographic import (
    NO_EFFECTS,
    Effects,
    RoughPrint,
    add_glare,
    disc_kernel,
    glare_points,
    segment_kernel,
)

# Samples per block when back-projecting rays in the constructor, and per band of rows
# when interpolating them from the pixel centres' (both bound temporary memory: the bands
# add a third of the rays' size at most, where interpolating the whole map at once
# doubled it; 2000 x 1500 px at s = 3, 432 MB of rays: 570 MB at the peak against 1033).
_RAY_BLOCK = 1 << 16
_RAY_BAND = 1 << 20
# Where ray maps are kept between processes, when set (`_ray_map`): a test run's or a
# benchmark's renders in many pool workers then trace each camera's rays once.
RAY_CACHE_ENV = "ROTVIS_RAY_CACHE_DIR"
# Samples per block when shading: small enough for the temporaries to stay in cache.
_SHADE_BLOCK = 1 << 16
# Rays closer than this to the board plane's horizon (n · d, with d = (x, y, 1)) miss it.
_GRAZING = 1e-6
# Board coordinate (pattern units) given to rays that miss the board plane: off the paper.
_FAR = np.float32(-1e9)


class Renderer:
    """Renders planar targets as seen by one camera, with exact lens distortion.

    `supersample` s gives s x s samples per pixel, at the centres of an s x s grid of
    sub-pixel cells. The ideal normalized ray of every sample is precomputed once
    and kept in `rays`: 16 bytes per sample (725 MB for 5 megapixels at s = 3), about
    1 s per megapixel at s = 3 (`_ray_map`). Rendering then shades blocks of sample rows
    small enough for their temporaries to stay in cache, into one float32 image of the
    samples (4 bytes per sample, a quarter of the rays), and only the samples that can
    see the board's paper (`_paper_rays`, `_near_paper`); it takes 0.1 to 0.2 s per
    megapixel at s = 3 on one core, as the board fills less or more of the image.
    """

    camera: CameraModel
    supersample: int
    rays: np.ndarray
    """Ideal normalized ray directions, float64 (2, H·s, W·s): ``rays[:, i, j]`` is
    (x, y) with (x, y, 1) the camera-frame direction seen by the sample at pixel
    position (u, v) = ((j + 0.5) / s - 0.5, (i + 0.5) / s - 0.5)."""

    def __init__(self, camera: CameraModel, supersample: int = 3):
        if isinstance(supersample, bool) or not isinstance(supersample, int) or supersample < 1:
            raise ValueError(f"supersample must be a positive integer, got {supersample!r}")
        width, height = camera.image_size
        s = supersample
        if width * s < 2 or height * s < 2:
            raise ValueError(f"image size {camera.image_size} is too small to render")
        self.camera = camera
        self.supersample = s
        key = (camera.camera_matrix.tobytes(), camera.dist_coeffs.tobytes(),
               tuple(camera.image_size), s)
        self.rays = _ray_map(*key)
        self._row_extents = _row_extents(*key)
        # Whole pixel rows per shading block, at least two sample rows (finite differences).
        self._block_rows = max(1, _SHADE_BLOCK // (width * s * s), -(-2 // s))

    def render(
        self,
        target: Target,
        R_board_in_camera: np.ndarray,
        t_board_in_camera_mm: np.ndarray,
        *,
        blur_sigma_px: float = 0.0,
        noise_std: float = 0.0,
        rng: np.random.Generator | None = None,
        black: float = 25,
        white: float = 230,
        background: float = 110,
        exposure: float = 1.0,
        vignetting: float = 0.0,
        effects: Effects = NO_EFFECTS,
        bits: int = 8,
    ) -> np.ndarray:
        """The greyscale image (H, W) of `target` in the pose (R, t) (board to camera, mm):
        uint8, or for `bits` of 9 to 16 uint16 as such a camera gives it (its values scaled
        to the whole 16-bit range: a 12-bit value v is v << 4, core.acquisition.capture).

        White paper with black print; everything off the paper, and every ray that
        misses the board plane (parallel to it, or meeting it behind the camera), sees
        `background`. Seen from behind, the board is blank paper. The print has the
        rough edges of `effects` (`core.twin.photographic`), and its glare adds light.
        Then, in this order, on the samples before they are averaged into pixels, as a
        lens blurs the image that the pixels then integrate: the defocus disc of
        `effects`, a Gaussian blur of `blur_sigma_px` px (optics, focus) and the motion
        blur of `effects` (blurring the pixels instead would keep the aliasing of the
        sharp edges they sampled, which moves detected corners by up to 0.01 px
        depending on where they fall among the pixels); the light times `exposure`
        (above 1, bright paper saturates) and times the lens's fall-off, 1 -
        `vignetting` (r / r_corner)^2 with r the distance from the principal point
        (0.3: the corners get 30 % less light); additive Gaussian noise of `noise_std`
        grey levels drawn from `rng` (required when noise_std > 0 or there is glare,
        whose places are drawn from it after the noise); rounding and clipping to
        0..255, or to the 2^bits - 1 steps of a deeper camera over those 255 grey levels
        (the same light and the same noise quantised more finely). The file's format
        (PNG, or JPEG: `core.twin.photographic.encode_jpeg`) is the writer's.
        """
        if exposure <= 0 or not 0 <= vignetting < 1:
            raise ValueError("exposure must be positive and vignetting in [0, 1)")
        if not 8 <= bits <= 16:
            raise ValueError("bits must be 8 to 16")
        if (noise_std > 0 or effects.glare_count) and rng is None:
            raise ValueError("noise_std > 0 and glare need a random generator (rng)")
        pattern = _pattern(target)
        width, height = self.camera.image_size
        s = self.supersample
        image = np.full((height, width), background, np.float32)
        noise = (rng.normal(0.0, noise_std, image.shape).astype(np.float32) if noise_std > 0
                 else None)
        R = np.asarray(R_board_in_camera, float).reshape(3, 3)
        t = np.asarray(t_board_in_camera_mm, float).reshape(3)
        to_board = _rays_to_board(R, t)
        rough = (_rough_print(target, effects.roughness_mm, effects.roughness_scale_mm,
                              effects.print_seed) if effects.roughness_mm else None)
        if to_board is not None:
            homography, front = to_board
            homography = pattern.from_board @ homography
            levels = (np.float32(background), np.float32(white - background),
                      np.float32(white - black))
            # Only the sample rows shaded or averaged into pixels are set (`_BackgroundRows`)
            samples = np.empty((height * s, width * s), np.float32)
            rows = _BackgroundRows(samples, levels[0])
            paper = _paper_rays(pattern, R, t)
            shaded = []  # (first row, end row, columns) of each block that sees the paper
            for y0 in range(0, height, self._block_rows):
                r0, r1 = y0 * s, min(height, y0 + self._block_rows) * s
                if paper is not None and not _overlap(self._row_extents[r0:r1], paper):
                    continue
                rows.fill(r0, r1)
                columns = self._shade(pattern, homography, front, r0, r1, levels, rough,
                                      samples[r0:r1])
                if columns is not None:
                    shaded.append((r0, r1, columns))
            lens = _lens_blurs(effects, blur_sigma_px, s)
            if effects.glare_count:
                places = glare_points(rng, effects.glare_count, target.object_points()) @ R.T + t
                places = places[places[:, 2] > 0]
                rows.fill(0, samples.shape[0])
                add_glare(samples, self.camera.project(places), effects.glare_px,
                          effects.glare_peak, s)
                shaded = [(0, samples.shape[0], slice(0, samples.shape[1]))]
            window = _blurred_window(shaded, sum(reach for reach, _ in lens), samples.shape)
            if window is not None:
                # the pixels whose samples the window holds; every other pixel averages
                # background samples alone, and stays the background it was made
                pixels = tuple(slice(w.start // s, -(-w.stop // s)) for w in window)
                rows.fill(pixels[0].start * s, pixels[0].stop * s)
                if lens:
                    part = samples[window]
                    for _, blur in lens:
                        part = blur(part)
                    samples[window] = part
                part = samples[pixels[0].start * s:pixels[0].stop * s,
                               pixels[1].start * s:pixels[1].stop * s]
                image[pixels] = cv2.resize(part, (part.shape[1] // s, part.shape[0] // s),
                                           interpolation=cv2.INTER_AREA)
        if exposure != 1 or vignetting:
            image *= self._light(exposure, vignetting)
        if noise is not None:
            image += noise
        if bits == 8:
            return np.clip(np.rint(image), 0, 255).astype(np.uint8)
        most = 2 ** bits - 1
        steps = np.clip(np.rint(image * np.float32(most / 255.0)), 0, most).astype(np.uint16)
        return steps << np.uint16(16 - bits)

    def _light(self, exposure: float, vignetting: float) -> np.ndarray:
        """Gain per pixel (H, W): exposure times the radial fall-off of the lens."""
        width, height = self.camera.image_size
        cx, cy = self.camera.camera_matrix[0, 2], self.camera.camera_matrix[1, 2]
        u = np.arange(width, dtype=np.float32) - np.float32(cx)
        v = np.arange(height, dtype=np.float32) - np.float32(cy)
        r2 = u[None, :] ** 2 + v[:, None] ** 2
        r2 /= max(cx**2 + cy**2, (width - 1 - cx) ** 2 + cy**2, cx**2 + (height - 1 - cy) ** 2,
                  (width - 1 - cx) ** 2 + (height - 1 - cy) ** 2)
        return np.float32(exposure) * (np.float32(1) - np.float32(vignetting) * r2)

    def _shade(self, pattern: _Pattern, homography: np.ndarray, front: bool, r0: int, r1: int,
               levels: tuple[np.float32, np.float32, np.float32], rough: RoughPrint | None,
               out: np.ndarray) -> slice | None:
        """Shade the samples of sample rows r0..r1 that see the paper into `out` (those
        rows of the samples, holding the background), the print's ink displaced by
        `rough` where given; returns the columns shaded (`_near_paper`), None if none."""
        # float32 from here on: 1e-4 px of ray precision is plenty to shade, and much faster.
        x = self.rays[0, r0:r1].astype(np.float32)
        y = self.rays[1, r0:r1].astype(np.float32)
        den = _affine(homography[2], x, y)
        qx = _affine(homography[0], x, y)
        qy = _affine(homography[1], x, y)
        miss = None
        if not den.min() > _GRAZING:
            miss = ~(den > _GRAZING)
            den[miss] = 1.0
        np.divide(1, den, out=den)
        qx *= den
        qy *= den
        if miss is not None:
            qx[miss] = _FAR
            qy[miss] = _FAR
        near = _near_paper(qx, qy, pattern.paper)
        if near is None:
            return None
        qx, qy = qx[:, near], qy[:, near]
        wx = _footprint(qx)
        wy = _footprint(qy)
        x0, x1, y0, y1 = pattern.paper
        paper = _coverage(qx, x0, x1, wx)
        paper *= _coverage(qy, y0, y1, wy)
        background, paper_step, ink_step = levels
        if front:
            if rough is not None:
                qx, qy = rough.displaced(qx, qy)
            face = pattern.ink(qx, qy, wx, wy)
            face *= -ink_step
            face += paper_step
        else:
            face = np.full_like(paper, paper_step)
        face *= paper
        face += background
        out[:, near] = face
        return near


class _BackgroundRows:
    """Which rows of a render's samples (H·s, W·s, float32, made empty) hold a value: each
    is set to the background when first asked for (`fill`), so that a render sets only
    the rows that it shades or averages into pixels (where the board fills a small part
    of the image, filling and averaging every sample took up to a quarter of a render)."""

    def __init__(self, samples: np.ndarray, background: np.float32):
        self.samples, self.background = samples, background
        self.filled = np.zeros(samples.shape[0], bool)

    def fill(self, r0: int, r1: int) -> None:
        """Set rows r0..r1 that hold no value yet to the background."""
        if self.filled[r0:r1].all():
            return
        empty = r0 + np.flatnonzero(~self.filled[r0:r1])
        for run in np.split(empty, np.flatnonzero(np.diff(empty) > 1) + 1):
            self.samples[run[0]:run[-1] + 1] = self.background
        self.filled[r0:r1] = True


def _paper_rays(pattern: _Pattern, R: np.ndarray, t: np.ndarray
                ) -> tuple[float, float, float, float] | None:
    """The extent (x min, x max, y min, y max) of the ideal normalized rays that can see
    the paper of a board in the pose (R, t): those that meet it, or pass within one
    pattern unit of it (a sample's footprint, `_near_paper`). None when the paper so
    grown is not wholly in front of the camera (then it bounds no rays)."""
    x0, x1, y0, y1 = pattern.paper
    corners = np.array([[x0 - 1, y0 - 1, 1], [x1 + 1, y0 - 1, 1], [x1 + 1, y1 + 1, 1],
                        [x0 - 1, y1 + 1, 1]], float) @ np.linalg.inv(pattern.from_board).T
    corners[:, 2] = 0.0  # board coordinates (mm) in the board's plane
    points = corners @ R.T + t
    if not (points[:, 2] > 0).all():
        return None
    x, y = points[:, 0] / points[:, 2], points[:, 1] / points[:, 2]
    return float(x.min()), float(x.max()), float(y.min()), float(y.max())


def _overlap(row_extents: np.ndarray, rays: tuple[float, float, float, float]) -> bool:
    """Whether the rays of sample rows of these extents (rows, 4: `_row_extents`) may
    fall among `rays` (x min, x max, y min, y max)."""
    x0, x1, y0, y1 = rays
    return bool(row_extents[:, 1].max() >= x0 and row_extents[:, 0].min() <= x1
                and row_extents[:, 3].max() >= y0 and row_extents[:, 2].min() <= y1)


def _lens_blurs(effects: Effects, blur_sigma_px: float, s: int) -> list[tuple[int, object]]:
    """The blurs of the samples, in their order (defocus, optics, motion): each its reach
    (samples from a sample to the farthest that it takes light from) and its filter."""
    blurs = []
    if effects.defocus_px > 0:
        disc = disc_kernel(effects.defocus_px * s)
        blurs.append((disc.shape[0] // 2, lambda a: cv2.filter2D(a, -1, disc)))
    if blur_sigma_px > 0:
        sigma = blur_sigma_px * s
        size = int(round(sigma * 8 + 1)) | 1  # OpenCV's kernel for a float image: 4 sigma
        blurs.append((size // 2, lambda a: cv2.GaussianBlur(a, (0, 0), sigma)))
    if effects.motion_px > 0:
        segment = segment_kernel(effects.motion_px * s, effects.motion_deg)
        blurs.append((max(segment.shape) // 2, lambda a: cv2.filter2D(a, -1, segment)))
    return blurs


def _blurred_window(shaded: list[tuple[int, int, slice]], reach: int, shape: tuple[int, int]
                    ) -> tuple[slice, slice] | None:
    """The samples that the lens's blurs can change: those within `reach` of the blocks
    shaded (first row, end row, columns; in the order of their rows); None if none were.
    Beyond them every sample and all it takes light from is background, which a blur
    leaves as it is (to a rounding of the blur's weights: 1e-5 grey levels), so the
    blurs run on this window alone."""
    if not shaded:
        return None
    rows = max(0, shaded[0][0] - reach), min(shape[0], shaded[-1][1] + reach)
    cols = (max(0, min(c.start for _, _, c in shaded) - reach),
            min(shape[1], max(c.stop for _, _, c in shaded) + reach))
    return slice(*rows), slice(*cols)


def _near_paper(qx: np.ndarray, qy: np.ndarray, paper: tuple[float, float, float, float]
                ) -> slice | None:
    """The columns of a block of samples (pattern coordinates qx, qy) that can see the
    paper, with two to spare on either side; None when none can.

    A sample sees the paper only within half its footprint (at most one unit,
    `_footprint`) of it, and its footprint is measured to the next column: outside these
    columns every sample sees the background alone, as `_shade` would compute it (its
    paper coverage is exactly 0), so shading them can be skipped. Most of an image does
    not see the board."""
    x0, x1, y0, y1 = paper
    inside = qx > np.float32(x0 - 1)
    inside &= qx < np.float32(x1 + 1)
    inside &= qy > np.float32(y0 - 1)
    inside &= qy < np.float32(y1 + 1)
    columns = np.flatnonzero(inside.any(axis=0))
    if columns.size == 0:
        return None
    return slice(max(0, columns[0] - 2), min(qx.shape[1], columns[-1] + 3))


@lru_cache(maxsize=6)
def _ray_map(matrix: bytes, distortion: bytes, size: tuple[int, int], s: int) -> np.ndarray:
    """`Renderer.rays` of the camera of these values (its float64 camera matrix and
    distortion coefficients as bytes, its (width, height) px) at `s` x `s` samples a
    pixel, read-only: traced (`_traced_rays`, seconds), or where $ROTVIS_RAY_CACHE_DIR
    names a folder, taken from the map traced there before by any process, memory-mapped
    (a file of another size, or one that does not load, is traced again and replaced).
    Cached in the process too: every renderer of one camera (a simulated rig's cameras,
    made again for each window, wizard or set) takes the same; six of them hold up to
    1.1 GB."""
    folder = os.environ.get(RAY_CACHE_ENV)
    path = Path(folder) / f"rays-{_ray_map_key(matrix, distortion, size, s)}.npy" \
        if folder else None
    width, height = size
    if path is not None and path.is_file():
        try:
            kept = np.load(path, mmap_mode="r")
            if kept.shape == (2, height * s, width * s) and kept.dtype == np.float64:
                return kept
        except (OSError, ValueError, EOFError):
            pass  # traced again, below
    rays = _traced_rays(matrix, distortion, size, s)
    if path is not None:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_with(path, lambda tmp: np.save(tmp, rays), durable=False)
        except OSError:
            pass  # a map that cannot be kept is traced again where needed
    return rays


def _ray_map_key(matrix: bytes, distortion: bytes, size: tuple[int, int], s: int) -> str:
    """A digest of what a ray map is traced from: the camera's values and the code that
    traces them (this module and the lens model's), so that a change to either never
    takes a map traced before it."""
    digest = hashlib.sha256(matrix + distortion + repr((tuple(size), s)).encode())
    for module in (__file__, core.geometry.camera.__file__):
        digest.update(Path(module).read_bytes())
    return digest.hexdigest()[:32]


def _traced_rays(matrix: bytes, distortion: bytes, size: tuple[int, int], s: int
                 ) -> np.ndarray:
    """The ray map of `_ray_map`, traced.

    Each sample's ray is first interpolated from the exact rays of the pixel centres
    around it (`_INTERPOLATION_STENCIL`: the map is smooth, so the guess is within about
    1e-12 of the ray), then checked against the lens model and finished by
    `CameraModel.normalized` to its 1e-9 px (one evaluation of the model where the
    guess holds): only the pixel centres (a ninth of the samples at s = 3) are inverted
    from OpenCV's first guess, where inverting every sample so took 4 s at 1280 x 1024
    px and s = 3 (now 1.4 s)."""
    camera = CameraModel(np.frombuffer(matrix).reshape(3, 3), np.frombuffer(distortion), size)
    width, height = size
    margin = int(_INTERPOLATION_STENCIL.max())
    centres = _exact_rays(camera, np.arange(-margin, width + margin, dtype=float),
                          np.arange(-margin, height + margin, dtype=float))
    offsets = [(b + 0.5) / s - 0.5 for b in range(s)]  # of the samples from their pixel's centre
    cols = width * s
    u = (np.arange(cols) + 0.5) / s - 0.5
    rays = np.empty((2, height * s, cols))
    band_rows = max(1, _RAY_BAND // (cols * s))  # pixel rows a band: bounds temporary memory
    for p0 in range(0, height, band_rows):
        p1 = min(height, p0 + band_rows)
        centred = centres[:, p0 : p1 + 2 * margin]  # the band's pixel rows and the margin's
        along_u = np.empty((2, centred.shape[1], cols))
        for b, offset in enumerate(offsets):
            along_u[:, :, b::s] = _interpolated(centred, offset, width, axis=2)
        guess = np.empty((2, (p1 - p0) * s, cols))
        for a, offset in enumerate(offsets):
            guess[:, a::s] = _interpolated(along_u, offset, p1 - p0, axis=1)
        v = (np.arange(p0 * s, p1 * s) + 0.5) / s - 0.5
        pixels = np.column_stack([np.tile(u, v.size), np.repeat(v, cols)])
        rays[:, p0 * s : p1 * s] = camera.normalized(
            pixels, start=guess.reshape(2, -1).T).T.reshape(2, v.size, cols)
    rays.flags.writeable = False
    return rays


@lru_cache(maxsize=6)
def _row_extents(matrix: bytes, distortion: bytes, size: tuple[int, int], s: int) -> np.ndarray:
    """The extent of each sample row's rays of `_ray_map` (rows, 4: x min, x max, y min,
    y max), by which `Renderer.render` passes over the rows that cannot see the paper."""
    rays = _ray_map(matrix, distortion, size, s)
    return np.column_stack([rays[0].min(axis=1), rays[0].max(axis=1), rays[1].min(axis=1),
                            rays[1].max(axis=1)])


# Pixel centres, from a sample's own, whose rays interpolate the sample's: five, exact
# for a map that is a polynomial of degree 4 over them.
_INTERPOLATION_STENCIL = np.arange(-2, 3)


def _exact_rays(camera: CameraModel, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The ideal normalized rays (2, v.size, u.size) of the pixels at columns u and rows v."""
    rays = np.empty((2, v.size, u.size))
    step = max(1, _RAY_BLOCK // u.size)
    for r0 in range(0, v.size, step):
        vs = v[r0 : r0 + step]
        pixels = np.column_stack([np.tile(u, vs.size), np.repeat(vs, u.size)])
        rays[:, r0 : r0 + vs.size] = camera.normalized(pixels).T.reshape(2, vs.size, u.size)
    return rays


def _interpolated(values: np.ndarray, offset: float, count: int, axis: int) -> np.ndarray:
    """Lagrange interpolation along `axis` of values given at whole steps (with the
    stencil's margin on either side) at `count` points `offset` steps (|offset| < 1/2)
    from the steps 0..count-1."""
    nodes = _INTERPOLATION_STENCIL.astype(float)
    margin = int(nodes.max())
    result = None
    for k, node in enumerate(nodes):
        others = np.delete(nodes, k)
        weight = np.prod((offset - others) / (node - others))
        index = [slice(None)] * values.ndim
        index[axis] = slice(margin + int(node), margin + int(node) + count)
        term = weight * values[tuple(index)]
        result = term if result is None else np.add(result, term, out=result)
    return result


def _rays_to_board(R: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, bool] | None:
    """The map of ideal normalized rays to the board plane, and whether its face is seen.

    Returns (G, front): G (3, 3) takes d = (x, y, 1) to homogeneous board coordinates
    (mm) G @ d = w (x_b, y_b, 1), scaled so that w > 0 exactly for the rays that meet
    the plane in front of the camera; front is True when the camera sees the printed
    face (it is on the side opposite the board's z axis). None when the camera lies in
    the board plane and sees it edge-on.
    """
    normal = R[:, 2]
    h = normal @ t  # signed distance of the camera from the plane, along -z_board
    if h == 0:
        return None
    rows = [h * R[:, k] - (R[:, k] @ t) * normal for k in (0, 1)]
    return np.sign(h) * np.vstack([*rows, normal]), bool(h > 0)


def _affine(row: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """row[0] x + row[1] y + row[2], in float32 like x and y."""
    a, b, c = row.astype(np.float32)
    out = x * a
    out += y * b
    out += c
    return out


def _footprint(q: np.ndarray) -> np.ndarray:
    """Extent of each sample's sub-pixel cell along the pattern coordinate q (pattern units).

    |dq/du| + |dq/dv| per sample step, by forward differences between neighbouring
    samples (the last column and row repeat their neighbour's). Capped at one pattern
    unit: larger footprints only occur where the pattern is far below the pixel
    resolution, or next to rays that miss the plane.
    """
    w = np.empty_like(q)
    np.subtract(q[:, 1:], q[:, :-1], out=w[:, :-1])
    w[:, -1] = w[:, -2]
    np.abs(w, out=w)
    dv = np.empty_like(q)
    np.subtract(q[1:], q[:-1], out=dv[:-1])
    dv[-1] = dv[-2]
    np.abs(dv, out=dv)
    w += dv
    np.clip(w, 1e-6, 1.0, out=w)
    return w


def _coverage(q: np.ndarray, lo: float, hi: float, w: np.ndarray) -> np.ndarray:
    """Fraction of each sample's footprint (width w) inside the interval lo <= q <= hi."""
    c = np.minimum(q - np.float32(lo), np.float32(hi) - q)
    c /= w
    c += np.float32(0.5)
    np.clip(c, 0.0, 1.0, out=c)
    return c


def _square_wave(q: np.ndarray, w: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """+1 on [2k - 1, 2k], -1 on [2k, 2k + 1], box-filtered over footprints w (units).

    q is first clamped to [lo, hi]: beyond, the wave keeps the value it has there.
    """
    g = np.clip(q, np.float32(lo), np.float32(hi))
    g *= np.float32(0.5)
    g -= np.float32(0.25)  # (q - 1/2) / 2: one period per unit
    g -= np.floor(g)
    g -= np.float32(0.5)
    np.abs(g, out=g)
    g *= np.float32(4.0)
    g -= np.float32(1.0)  # twice the signed distance (units) to the nearest edge
    g /= w
    np.clip(g, -1.0, 1.0, out=g)
    return g


class _Pattern(Protocol):
    """A target's print in pattern units (a scaled board frame).

    from_board: (3, 3) affine map of board mm to pattern units; paper: the paper's
    extent (x0, x1, y0, y1) in pattern units; ink(qx, qy, wx, wy): ink coverage in
    0..1 (float32) of samples at pattern coordinates (qx, qy) with footprints (wx, wy).
    """

    from_board: np.ndarray
    paper: tuple[float, float, float, float]

    def ink(self, qx: np.ndarray, qy: np.ndarray, wx: np.ndarray,
            wy: np.ndarray) -> np.ndarray: ...


class _Checkers:
    """Chessboard squares of one unit (the square size); inner corner (i, j) at (j, i).

    cols x rows inner corners, so (cols + 1) x (rows + 1) squares covering
    [-1, cols] x [-1, rows]; the corner square at (-1, -1) is black when
    `first_black`. Paper extends one square beyond the squares.
    """

    def __init__(self, cols: int, rows: int, square_mm: float, first_black: bool = True):
        self.cols, self.rows = cols, rows
        self.sign = np.float32(1.0 if first_black else -1.0)
        self.from_board = np.diag([1 / square_mm, 1 / square_mm, 1.0])
        self.paper = (-2.0, cols + 1.0, -2.0, rows + 1.0)

    def ink(self, qx, qy, wx, wy):
        # Box-filtering a product of functions of x and of y over an axis-aligned box
        # is the product of the filtered factors: the checker is (1 + Sx Sy) / 2.
        # The squares end at an edge of the wave; clamping to the centres of the outer
        # squares keeps their colour up to and across that edge, where the coverage
        # of the squares' area takes over.
        checker = _square_wave(qx, wx, -0.5, self.cols - 0.5)
        checker *= _square_wave(qy, wy, -0.5, self.rows - 0.5)
        checker *= self.sign
        checker += np.float32(1.0)
        checker *= np.float32(0.5)
        checker *= _coverage(qx, -1.0, self.cols, wx)
        checker *= _coverage(qy, -1.0, self.rows, wy)
        return checker


class _Dots:
    """Round dots of a circle grid in units of the spacing.

    The dots form rectangular sub-lattices (origin x, origin y, step, count x,
    count y): one for a symmetric grid, the even and the odd rows for an asymmetric
    one. The nearest dot of a sub-lattice is its per-axis clamped rounding.
    """

    def __init__(self, target: Target):
        cols, rows = target.pattern_size
        s = target.spacing_mm
        if target.kind == "circles":
            self.lattices = [(0.0, 0.0, 1.0, cols, rows)]
        else:
            self.lattices = [(0.0, 0.0, 2.0, cols, (rows + 1) // 2),
                             (1.0, 1.0, 2.0, cols, rows // 2)]
        self.radius = np.float32(target.dot_diameter_mm / 2 / s)
        self.from_board = np.diag([1 / s, 1 / s, 1.0])
        points = target.object_points()[:, :2] / s
        (x0, y0), (x1, y1) = points.min(axis=0) - 1.0, points.max(axis=0) + 1.0
        self.paper = (x0, x1, y0, y1)

    def ink(self, qx, qy, wx, wy):
        nearest = None
        for ox, oy, step, nx, ny in self.lattices:
            d2 = _lattice_offset(qx, ox, step, nx)
            d2 *= d2
            dy = _lattice_offset(qy, oy, step, ny)
            dy *= dy
            d2 += dy
            nearest = d2 if nearest is None else np.minimum(nearest, d2, out=nearest)
        rho = np.sqrt(nearest, out=nearest)  # distance to the nearest dot centre
        dot = self.radius - rho
        dot /= _footprint(rho)
        dot += np.float32(0.5)
        np.clip(dot, 0.0, 1.0, out=dot)
        return dot


def _lattice_offset(q: np.ndarray, origin: float, step: float, count: int) -> np.ndarray:
    """q minus the nearest of the positions origin + k step, k = 0..count-1."""
    k = q - np.float32(origin)
    k *= np.float32(1 / step)
    np.rint(k, out=k)
    np.clip(k, 0, count - 1, out=k)
    k *= np.float32(-step)
    k += q
    k -= np.float32(origin)
    return k


class _Charuco(_Checkers):
    """A ChArUco board: squares drawn as a chessboard, markers sampled from OpenCV.

    OpenCV's `CharucoBoard.generateImage` is the authority on which squares are black
    and on the markers' bits, ids and placement; its frame has the origin at the
    board's outer corner, so our point 0 (the first inner corner) is its (s, s), i.e.
    the squares cover [-1, cols - 1] x [-1, rows - 1] in our square units. The black
    squares are rendered analytically like a chessboard's (exact, anti-aliased corners);
    the markers come from the generated image with the black squares erased, at a
    resolution that makes marker cells whole texture pixels, box-filtered over each
    sample's footprint like the rest (`_texel_coordinate`).
    """

    def __init__(self, target: Target):
        cols, rows = target.grid
        dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, target.dictionary))
        board = cv2.aruco.CharucoBoard((cols, rows), target.spacing_mm, target.marker_mm,
                                       dictionary)
        n = _texels_per_square(target.marker_mm / target.spacing_mm,
                               dictionary.markerSize + 2)
        image = board.generateImage((cols * n, rows * n), marginSize=0, borderBits=1)
        ink = (image < 128).astype(np.float32)
        squares = ink.reshape(rows, n, cols, n)
        black = squares[:, 0, :, 0] == 1  # a square's corner texel: never a marker's
        parity = (np.add.outer(np.arange(rows), np.arange(cols)) % 2 == 0)
        if not ((black == parity).all() or (black == ~parity).all()):
            raise ValueError("OpenCV's ChArUco squares do not alternate as a chessboard's")
        squares.transpose(0, 2, 1, 3)[black] = 0  # keep only the markers
        super().__init__(cols - 1, rows - 1, target.spacing_mm, first_black=bool(black[0, 0]))
        self.markers = ink
        self.texels = np.float32(n)

    def ink(self, qx, qy, wx, wy):
        checker = super().ink(qx, qy, wx, wy)
        markers = cv2.remap(self.markers, _texel_coordinate(qx, wx, self.texels),
                            _texel_coordinate(qy, wy, self.texels), cv2.INTER_LINEAR,
                            borderMode=cv2.BORDER_CONSTANT, borderValue=0)
        return np.maximum(checker, markers, out=checker)


def _texel_coordinate(q: np.ndarray, w: np.ndarray, texels: np.float32) -> np.ndarray:
    """remap coordinate that makes bilinear lookup box-filter a texture of hard texels.

    Texel k covers [k, k + 1) of c = (q + 1) n (n texels per square). Of a footprint
    w n wide at c, the fraction t = clip(1/2 + (c - e) / (w n)) lies beyond the nearest
    texel boundary e; bilinear lookup at e - 1 + t (remap puts texel centres at
    integers) weighs the two texels by exactly those fractions (to remap's 1/32).
    """
    c = q * texels
    c += texels
    e = np.rint(c)
    c -= e
    c /= w
    c /= texels
    c += np.float32(0.5)
    np.clip(c, 0.0, 1.0, out=c)
    c += e
    c -= np.float32(1.0)
    return c


def _texels_per_square(marker_ratio: float, cells: int, most: int = 256) -> int:
    """Texels per square that make marker cells and the marker's inset whole texels.

    The marker (marker_ratio squares wide, `cells` cells including its border) sits
    centred in its square. When no count up to `most` works (an irrational-looking
    ratio), `most` texels per square keep generateImage's rounding of the markers'
    placement below 1/256 of a square, irrelevant to their only job (being decoded).
    """
    for n in range(1, most + 1):
        cell = n * marker_ratio / cells
        inset = n * (1 - marker_ratio) / 2
        if abs(cell - round(cell)) < 1e-6 and abs(inset - round(inset)) < 1e-6 and cell >= 1:
            return n
    return most


@lru_cache(maxsize=4)
def _rough_print(target: Target, amplitude_mm: float, scale_mm: float, seed: int) -> RoughPrint:
    """The rough print of a target over its paper, in its pattern's units (cached: the
    same print in every image of it)."""
    pattern = _pattern(target)
    units_per_mm = float(pattern.from_board[0, 0])
    return RoughPrint(pattern.paper, amplitude_mm * units_per_mm, scale_mm * units_per_mm, seed)


@lru_cache(maxsize=16)
def _pattern(target: Target) -> _Pattern:
    """The print of a target (cached: a ChArUco texture takes a moment to generate)."""
    if target.kind == "chessboard":
        cols, rows = target.pattern_size
        return _Checkers(cols, rows, target.spacing_mm)
    if target.kind in ("circles", "acircles"):
        return _Dots(target)
    if target.kind == "charuco":
        return _Charuco(target)
    raise ValueError(f"cannot render a target of kind {target.kind!r}")
