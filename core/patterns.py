"""Targets to print, at exact scale: the shapes of a chessboard, a circle grid or a
ChArUco board on a sheet, and the sheet as SVG (`rotvis pattern`; the PDF is drawn
from the same shapes).

The sheet's frame: mm from its top-left corner, x right, y down. The board's point 0
sits at (`margin`, `margin`) plus one square for a chessboard, so that the squares'
layout is the one the detector and the twin use (the square diagonally before point 0
is black). The margin carries the target's description and a 100 mm scale bar to check
the print with a ruler.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from core.targets import Target

SCALE_BAR_MM = 100.0


@dataclass(frozen=True)
class Sheet:
    """What to print: black rectangles (x, y, w, h) and discs (cx, cy, r), mm."""

    width_mm: float
    height_mm: float
    rectangles: list[tuple[float, float, float, float]] = field(default_factory=list)
    discs: list[tuple[float, float, float]] = field(default_factory=list)
    label: str = ""
    scale_bar: tuple[float, float, float] = (0.0, 0.0, SCALE_BAR_MM)  # x, y, length


def sheet(target: Target, margin_mm: float = 15.0) -> Sheet:
    """The target laid out on a sheet with `margin_mm` of paper round it and a margin
    strip below for the label and the scale bar."""
    s = target.spacing_mm
    cols, rows = target.grid
    rectangles, discs = [], []
    if target.kind == "chessboard":  # (cols + 1) x (rows + 1) squares
        board_w, board_h = (cols + 1) * s, (rows + 1) * s
        for a in range(cols + 1):
            for b in range(rows + 1):
                if (a + b) % 2 == 0:
                    rectangles.append((margin_mm + a * s, margin_mm + b * s, s, s))
    elif target.kind in ("circles", "acircles"):
        points = target.object_points()[:, :2]
        low, high = points.min(axis=0) - s, points.max(axis=0) + s
        board_w, board_h = high - low
        radius = target.dot_diameter_mm / 2
        discs = [(margin_mm + x - low[0], margin_mm + y - low[1], radius) for x, y in points]
    else:
        board_w, board_h, rectangles = _charuco(target, margin_mm)
    strip = 22.0  # below the board: the label and the scale bar
    width = max(board_w + 2 * margin_mm, SCALE_BAR_MM + 2 * margin_mm)
    height = board_h + 2 * margin_mm + strip
    label = (f"rotvis {_describe(target)}. Print at 100 %: the bar below is "
             f"{SCALE_BAR_MM:g} mm.")
    return Sheet(float(width), float(height), rectangles, discs, label,
                 (margin_mm, board_h + margin_mm + strip - 6.0, SCALE_BAR_MM))


def _describe(target: Target) -> str:
    cols, rows = target.grid
    s = f"{target.spacing_mm:g} mm"
    if target.kind == "chessboard":
        return f"chessboard {cols}x{rows} inner corners, squares of {s}"
    if target.kind == "charuco":
        return (f"ChArUco {cols}x{rows} squares of {s}, markers of {target.marker_mm:g} mm, "
                f"{target.dictionary}")
    shape = "asymmetric circle grid" if target.kind == "acircles" else "circle grid"
    return f"{shape} {cols}x{rows}, spacing {s}, dots of {target.dot_diameter_mm:g} mm"


def _charuco(target: Target, margin_mm: float):
    """OpenCV's board image (the authority on markers and squares) as black runs."""
    import cv2

    cols, rows = target.grid
    dictionary = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, target.dictionary))
    board = cv2.aruco.CharucoBoard((cols, rows), target.spacing_mm, target.marker_mm,
                                   dictionary)
    per_square = 60
    image = board.generateImage((cols * per_square, rows * per_square), marginSize=0,
                                borderBits=1)
    texel = target.spacing_mm / per_square
    rectangles = []
    for y, row in enumerate(image < 128):
        edges = np.flatnonzero(np.diff(np.concatenate([[0], row.astype(np.int8), [0]])))
        for start, stop in zip(edges[::2], edges[1::2], strict=True):
            rectangles.append((margin_mm + start * texel, margin_mm + y * texel,
                               (stop - start) * texel, texel))
    return cols * target.spacing_mm, rows * target.spacing_mm, rectangles


def svg(page: Sheet) -> str:
    """The sheet as SVG text, its size in mm (exact on print at 100 %)."""
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{page.width_mm:g}mm" '
           f'height="{page.height_mm:g}mm" viewBox="0 0 {page.width_mm:g} {page.height_mm:g}">',
           f'<rect x="0" y="0" width="{page.width_mm:g}" height="{page.height_mm:g}" '
           'fill="white"/>', '<g fill="black" shape-rendering="crispEdges">']
    out += [f'<rect x="{x:.4f}" y="{y:.4f}" width="{w:.4f}" height="{h:.4f}"/>'
            for x, y, w, h in page.rectangles]
    out += [f'<circle cx="{x:.4f}" cy="{y:.4f}" r="{r:.4f}"/>' for x, y, r in page.discs]
    out.append("</g>")
    x, y, length = page.scale_bar
    out.append(f'<rect x="{x:g}" y="{y:g}" width="{length:g}" height="1.5" fill="black"/>')
    out.append(f'<text x="{x:g}" y="{y - 3:g}" font-family="sans-serif" font-size="3.5">'
               f"{_escape(page.label)}</text>")
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
