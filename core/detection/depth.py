"""Greyscale images of 8 or 16 bits, and what each use of them needs.

A grab or an image file is uint8, or uint16 for a camera of 10 to 16 bits with its values
scaled to the whole 16-bit range (a 12-bit value v is v << 4: core.acquisition.capture).
Three conversions, each done here only:

- `grey_levels`: the image as float, in 8-bit grey levels (uint16 / 257), for what
  measures the image (the corners' saddle fit, the dots' centroids, the checks that
  judge corners by their noise): their thresholds keep their meaning whatever the depth.
- `finder_copy`: the 8-bit copy OpenCV's finders need (CV_8U): an 8-bit image as it is;
  a deeper one in those grey levels, brightened where it is dim (its brightest pixels
  under 255 / MOST_FINDER_GAIN grey levels), so that an underexposed frame of a 12-bit
  camera gives the finders the steps of grey it has rather than the few of its high byte.
- `display_copy`: the 8-bit copy a view draws: the grey levels as they are, so that an
  underexposed frame looks underexposed.
"""

from __future__ import annotations

import numpy as np

FULL_SCALE = 257.0  # a uint16 value over this is in 8-bit grey levels (65535 -> 255)
# The finders' copy is brightened at most this many times: a 12-bit camera's four bits
# more than 8 (a 12-bit frame whose brightest pixels reach 1/16 of its range still
# shows every one of its steps of grey to the finders; a gain beyond it would only
# brighten its noise)
MOST_FINDER_GAIN = 16.0
# The brightness judged: this percentile of every 4th pixel of every 4th row (a few
# hot pixels or a small highlight do not hold the gain down; they saturate)
BRIGHT_PERCENTILE = 99.9


def _check_depth(image: np.ndarray) -> None:
    if image.dtype not in (np.uint8, np.uint16):
        raise TypeError(f"a greyscale image is uint8 or uint16, not {image.dtype}")


def grey_levels(image: np.ndarray, dtype=np.float32) -> np.ndarray:
    """`image` (uint8 or uint16) as `dtype` in 8-bit grey levels: uint8 values as they
    are, uint16 ones over 257 (0 to 255 both)."""
    _check_depth(image)
    if image.dtype == np.uint8:
        return image.astype(dtype)
    return np.multiply(image, dtype(1.0 / FULL_SCALE), dtype=dtype)


def finder_gain(image: np.ndarray) -> float:
    """How many times `finder_copy` brightens `image`: 1 for an 8-bit image or a bright
    one, up to MOST_FINDER_GAIN for a dim one, so that its BRIGHT_PERCENTILE reaches 255
    grey levels."""
    _check_depth(image)
    if image.dtype == np.uint8 or image.size == 0:
        return 1.0
    bright = float(np.percentile(image[::4, ::4], BRIGHT_PERCENTILE)) / FULL_SCALE
    return float(np.clip(255.0 / max(bright, 1e-9), 1.0, MOST_FINDER_GAIN))


def finder_copy(image: np.ndarray) -> np.ndarray:
    """The 8-bit copy of `image` OpenCV's finders take: an 8-bit image itself, a 16-bit
    one in grey levels times `finder_gain`, rounded, saturated at 255."""
    import cv2

    _check_depth(image)
    if image.dtype == np.uint8:
        return image
    return cv2.convertScaleAbs(image, alpha=finder_gain(image) / FULL_SCALE)


def display_copy(image: np.ndarray) -> np.ndarray:
    """The 8-bit copy of `image` a view draws: an 8-bit image itself, a 16-bit one in grey
    levels (uint16 / 257, rounded)."""
    import cv2

    _check_depth(image)
    if image.dtype == np.uint8:
        return image
    return cv2.convertScaleAbs(image, alpha=1.0 / FULL_SCALE)
