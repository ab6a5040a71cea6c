"""Seed 000's published tables 2 and 3: pixel pairs before and after a turn, and l.

Each row: turn (deg), feature a and b before (px), a and b after (px), their distance
D (mm), the printed l (mm). The camera: f = 1700 px, principal point (600, 500).
Table 2 is the linear model, Table 3 the distorted one (l computed as if linear).
"""

import numpy as np

from core.procedures.offset_closed_form import distance_from_pairs

SEED_000 = {"f": (1700.0, 1700.0), "c": (600.0, 500.0)}
TABLE_2 = [
    (6, (1000, 810), (730, 810), (805.79, 804.28), (541.27, 809.32), 135, 50.0),
    (6, (1030, 720), (790, 720), (834.65, 715.55), (600.80, 718.71), 120, 50.0),
    (12, (1000, 810), (730, 810), (616.59, 802.21), (351.12, 812.26), 135, 50.0),
    (12, (1030, 720), (790, 720), (645.04, 713.71), (411.63, 719.98), 120, 50.0),
    (18, (1000, 810), (730, 810), (427.79, 803.66), (154.86, 818.99), 135, 50.0),
    (18, (1030, 720), (790, 720), (456.50, 714.35), (217.86, 723.87), 120, 50.0),
]
TABLE_3 = [
    (6, (999.62, 809.28), (729.91, 809.40), (805.60, 803.68), (541.49, 808.65), 135, 49.33),
    (6, (1029.64, 719.50), (789.89, 719.70), (834.50, 715.22), (600.86, 718.44), 120, 49.02),
    (12, (999.62, 809.28), (729.91, 809.40), (616.66, 801.63), (351.99, 811.25), 135, 48.94),
    (12, (1029.64, 719.50), (789.89, 719.70), (645.05, 713.47), (412.07, 719.49), 120, 49.46),
    (18, (999.62, 809.28), (729.91, 809.40), (428.33, 802.84), (156.72, 817.65), 135, 48.32),
    (18, (1029.64, 719.50), (789.89, 719.70), (456.80, 713.96), (219.27, 723.01), 120, 49.12),
]


def row_distance(row, pixels: np.ndarray | None = None) -> float:
    """l (mm) of one row by the corrected closed form (optionally with other pixels)."""
    turn, *points, distance, _ = row
    pixels = np.array(points, float) if pixels is None else pixels
    norm = (pixels - SEED_000["c"]) / SEED_000["f"]
    return float(distance_from_pairs(norm[0:1], norm[1:2], norm[2:3], norm[3:4], [distance],
                                     turn)[0])


def rounding_allowance(row) -> float:
    """How far from the printed l the rounding of the printed pixels (±0.005 px) and of l
    itself (±0.005 mm) can take the computed one, to first order (mm)."""
    pixels = np.array(row[1:5], float)
    gradient = np.zeros_like(pixels)
    for index in np.ndindex(pixels.shape):
        step = pixels.copy()
        step[index] += 1e-4
        gradient[index] = (row_distance(row, step) - row_distance(row)) / 1e-4
    return 0.005 * float(np.abs(gradient).sum()) + 0.005
