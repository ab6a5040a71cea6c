"""The photographic effects of a lab's pictures that the twin renders on request: defocus,
motion blur, glare, a printed board's rough edges (`Effects`, given to
`core.twin.render.Renderer.render`), and JPEG compression (`encode_jpeg`, when the image
is written).

Every effect is off by default, and then the render is the same, bit for bit, as without
this module. Each acts where it acts in a camera:
- edge roughness on the print, in board coordinates (it moves with the board and is the
  same in every image of one print): the pattern is printed at board points displaced by
  a smooth random field (`RoughPrint`), zero-mean, so that edges and corners are off by
  that field, as a real print's are; the truth keeps the design's corners, which are also
  what a calibration takes as the board's points;
- glare on the light that reaches the lens: specular highlights add their light to the
  board's (the sensor clips the sum at 255);
- defocus (a disc, the image of a point out of focus through a round aperture) and
  motion (a segment: the image moves uniformly along it during the exposure) on that
  light before the pixels integrate it, as the optical blur is (`render`'s docstring);
  the motion's segment is centred, so that the corners' truth is where they are at
  mid-exposure; within their reach of the image's border they see the image mirrored
  beyond it, as the optical blur does (a simulated set keeps its targets off the border);
- JPEG on the finished 8-bit image.

Units: px of the image (origin at the centre of the top-left pixel), degrees in the
image from +u (right) towards +v (down), grey levels 0..255, mm in the board frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

# A highlight's halo beyond its saturated core: a Gaussian fall-off of this sigma, per px
# of the core's radius (a lamp's reflection on a semi-gloss print has a soft rim).
GLARE_HALO_PER_RADIUS = 0.5
GLARE_REACH_HALOS = 4.0  # the halo is drawn out to this many sigmas beyond the core
# The rough print's field is sampled on a grid of this many texels per correlation length
# (bilinear lookup of a Gaussian-smoothed field of sigma 2 texels is good to 1 %), on at
# most ROUGH_MOST_TEXELS a side (a coarser grid on a board larger than 2000 correlation
# lengths).
ROUGH_TEXELS_PER_SCALE = 2.0
ROUGH_MOST_TEXELS = 4096
DISC_SUBCELLS = 8  # sub-cells a side of each kernel cell when measuring its disc coverage
SEGMENT_SAMPLES_PER_CELL = 8  # points per kernel cell along the motion segment


@dataclass(frozen=True)
class Effects:
    """Photographic effects of one render; the defaults are off.

    defocus_px: radius of the defocus disc (pillbox) in px; every point of the scene is
    spread evenly over a disc of this radius.
    motion_px, motion_deg: the image moves `motion_px` px along the direction
    `motion_deg` during the exposure, at a constant speed; the truth is the image at
    mid-exposure (the render averages it shifted from -motion_px/2 to +motion_px/2).
    glare_count, glare_px, glare_peak: specular highlights per image, each centred on a
    random point of the rectangle of the target's points (`glare_points`, drawn from the
    render's generator after its noise), with
    a core of radius `glare_px` px where it adds `glare_peak` grey levels of light, and a
    Gaussian halo beyond (sigma GLARE_HALO_PER_RADIUS x the radius).
    roughness_mm, roughness_scale_mm, print_seed: the print's edges are off by a random
    field of RMS `roughness_mm` mm along each board axis, white noise smoothed by a
    Gaussian of sigma `roughness_scale_mm` mm (its correlation length), drawn from
    `print_seed` (one print: the same field in every image of it).
    """

    defocus_px: float = 0.0
    motion_px: float = 0.0
    motion_deg: float = 0.0
    glare_count: int = 0
    glare_px: float = 12.0
    glare_peak: float = 255.0
    roughness_mm: float = 0.0
    roughness_scale_mm: float = 0.5
    print_seed: int = 0

    def __post_init__(self):
        finite = all(math.isfinite(getattr(self, f.name)) for f in fields(self))
        if not (finite and self.defocus_px >= 0 and self.motion_px >= 0
                and self.glare_count >= 0 and self.glare_px > 0 and 0 < self.glare_peak <= 255
                and self.roughness_mm >= 0 and self.roughness_scale_mm > 0):
            raise ValueError(f"impossible photographic effects: {self}")

    @property
    def on(self) -> dict:
        """The effects that are on, as {field: value} (for the image set's record)."""
        glare = ("glare_count", "glare_px", "glare_peak") if self.glare_count else ()
        motion = ("motion_px", "motion_deg") if self.motion_px else ()
        rough = ("roughness_mm", "roughness_scale_mm") if self.roughness_mm else ()
        defocus = ("defocus_px",) if self.defocus_px else ()
        return {name: getattr(self, name) for name in (*defocus, *motion, *glare, *rough)}


NO_EFFECTS = Effects()


def disc_kernel(radius: float) -> np.ndarray:
    """The pillbox of `radius` (kernel cells) as a normalized float32 kernel: each cell
    weighs the area of the disc it covers (measured on DISC_SUBCELLS² sub-cells)."""
    reach = int(math.ceil(radius - 0.5)) if radius > 0.5 else 0
    n = DISC_SUBCELLS
    offsets = (np.arange(n) + 0.5) / n - 0.5
    axis = (np.arange(-reach, reach + 1)[:, None] + offsets[None, :]).ravel()
    inside = (axis[:, None] ** 2 + axis[None, :] ** 2 <= radius**2).astype(np.float64)
    size = 2 * reach + 1
    kernel = inside.reshape(size, n, size, n).sum(axis=(1, 3))
    return (kernel / kernel.sum()).astype(np.float32)


def segment_kernel(length: float, angle_deg: float) -> np.ndarray:
    """A uniform segment of `length` (kernel cells) centred on the kernel's middle cell,
    along `angle_deg` (from +x towards +y, the image's u and v), as a normalized float32
    kernel: points spread evenly along it, each shared bilinearly between the four
    nearest cells (the segment is symmetric about the middle, so the kernel is too)."""
    direction = np.array([math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))])
    reach = int(math.ceil(length / 2 * np.abs(direction).max())) + 1
    count = max(2, int(math.ceil(length * SEGMENT_SAMPLES_PER_CELL)) + 1)
    along = np.linspace(-length / 2, length / 2, count)
    weight = np.full(count, 1.0)
    weight[[0, -1]] = 0.5  # the trapezoid rule of the segment's even spread
    points = along[:, None] * direction + reach
    base = np.floor(points).astype(int)
    frac = points - base
    size = 2 * reach + 1
    kernel = np.zeros((size, size))
    for dx, dy in ((0, 0), (1, 0), (0, 1), (1, 1)):
        share = (frac[:, 0] if dx else 1 - frac[:, 0]) * (frac[:, 1] if dy else 1 - frac[:, 1])
        np.add.at(kernel, (base[:, 1] + dy, base[:, 0] + dx), weight * share)
    return (kernel / kernel.sum()).astype(np.float32)


def glare_points(rng: np.random.Generator, count: int, points_mm: np.ndarray) -> np.ndarray:
    """`count` places (count, 3) mm of highlights in the board frame, uniformly random over
    the rectangle that the target's points `points_mm` (N, 3) span."""
    low, high = points_mm[:, :2].min(axis=0), points_mm[:, :2].max(axis=0)
    xy = low + rng.random((count, 2)) * (high - low)
    return np.column_stack([xy, np.zeros(count)])


def add_glare(samples: np.ndarray, centres_px: np.ndarray, radius_px: float, peak: float,
              supersample: int) -> None:
    """Add highlights of core radius `radius_px` and `peak` grey levels, centred at
    `centres_px` (N, 2) px, to `samples` (H·s, W·s) float32 in place: `peak` within the
    core, a Gaussian fall-off (sigma GLARE_HALO_PER_RADIUS x radius) beyond."""
    s = supersample
    radius, halo = radius_px * s, GLARE_HALO_PER_RADIUS * radius_px * s
    reach = radius + GLARE_REACH_HALOS * halo
    rows, cols = samples.shape
    for u, v in centres_px:
        cu, cv = (u + 0.5) * s - 0.5, (v + 0.5) * s - 0.5  # in sample units
        c0, c1 = max(0, int(cu - reach)), min(cols, int(cu + reach) + 2)
        r0, r1 = max(0, int(cv - reach)), min(rows, int(cv + reach) + 2)
        if c0 >= c1 or r0 >= r1:
            continue
        x = np.arange(c0, c1, dtype=np.float32) - np.float32(cu)
        y = np.arange(r0, r1, dtype=np.float32) - np.float32(cv)
        beyond = np.sqrt(x[None, :] ** 2 + y[:, None] ** 2) - np.float32(radius)
        np.maximum(beyond, 0, out=beyond)
        light = np.exp(-0.5 * (beyond / np.float32(halo)) ** 2)
        samples[r0:r1, c0:c1] += np.float32(peak) * light


class RoughPrint:
    """A print's random edge displacement in pattern units (the renderer's scaled board
    frame): the pattern printed at q is the design's at q + d(q), with d each component an
    independent Gaussian-smoothed white noise field, mean zero and RMS `amplitude` over
    the paper, sampled on a grid over the paper `extent` (x0, x1, y0, y1) and looked up
    bilinearly; zero beyond the paper."""

    def __init__(self, extent: tuple[float, float, float, float], amplitude: float,
                 scale: float, seed: int):
        import cv2

        x0, x1, y0, y1 = extent
        self.texel = max(scale / ROUGH_TEXELS_PER_SCALE,
                         max(x1 - x0, y1 - y0) / (ROUGH_MOST_TEXELS - 3))
        self.origin = (np.float32(x0 - self.texel), np.float32(y0 - self.texel))
        shape = (int(math.ceil((y1 - y0) / self.texel)) + 3,
                 int(math.ceil((x1 - x0) / self.texel)) + 3)
        rng = np.random.default_rng(seed)
        self.fields = []
        for _ in range(2):
            field = cv2.GaussianBlur(rng.standard_normal(shape).astype(np.float32), (0, 0),
                                     scale / self.texel)
            field -= field.mean()
            field *= np.float32(amplitude / field.std())
            self.fields.append(field)

    def displaced(self, qx: np.ndarray, qy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The design's coordinates (qx + dx, qy + dy) printed at (qx, qy), float32."""
        import cv2

        rows, cols = self.fields[0].shape
        inverse = np.float32(1 / self.texel)
        mx = np.clip((qx - self.origin[0]) * inverse, -1, cols)
        my = np.clip((qy - self.origin[1]) * inverse, -1, rows)
        dx, dy = (cv2.remap(f, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT,
                            borderValue=0) for f in self.fields)
        dx += qx
        dy += qy
        return dx, dy


def encode_jpeg(image: np.ndarray, quality: int) -> bytes:
    """The 8-bit image as a baseline JPEG file at `quality` 1..100 (the IJG scale that
    OpenCV, Pillow and cameras use; 75 is libjpeg's default, 95 a camera's 'fine')."""
    import cv2

    if isinstance(quality, bool) or not isinstance(quality, int) or not 1 <= quality <= 100:
        raise ValueError(f"JPEG quality must be a whole number from 1 to 100, got {quality!r}")
    encoded, data = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not encoded:
        raise ValueError("OpenCV cannot encode this image as JPEG")
    return data.tobytes()
