"""The application's icon, from resources/icons/rotvis.svg: rotvis.png (256 x 256, for the
Linux .desktop entry) and rotvis.ico (16 to 256 px, for the Windows executable), both
committed beside the SVG. Run it again after changing the SVG:

    .venv/bin/python installer/render_icon.py

Drawn with Qt's own SVG renderer (PySide6's QtSvg), so nothing else is needed; the .ico
holds one PNG per size (Windows Vista and later read those).
"""

from __future__ import annotations

import struct
import sys
from pathlib import Path

ICONS = Path(__file__).resolve().parents[1] / "resources" / "icons"
ICO_SIZES = (16, 24, 32, 48, 64, 128, 256)


def render_png(renderer, size: int) -> bytes:
    """The SVG drawn at size x size, as PNG bytes (transparent around the rounded square)."""
    from PySide6 import QtCore, QtGui

    image = QtGui.QImage(size, size, QtGui.QImage.Format_ARGB32_Premultiplied)
    image.fill(QtCore.Qt.transparent)
    painter = QtGui.QPainter(image)
    painter.setRenderHint(QtGui.QPainter.Antialiasing)
    painter.setRenderHint(QtGui.QPainter.SmoothPixmapTransform)
    renderer.render(painter, QtCore.QRectF(0, 0, size, size))
    painter.end()
    data = QtCore.QByteArray()
    buffer = QtCore.QBuffer(data)
    buffer.open(QtCore.QIODevice.WriteOnly)
    if not image.save(buffer, "PNG"):
        raise RuntimeError(f"could not encode the {size} px icon as PNG")
    buffer.close()
    return bytes(data)


def ico(images: dict[int, bytes]) -> bytes:
    """An ICO file of PNG images: the header, one 16-byte entry per image, the images."""
    header = struct.pack("<HHH", 0, 1, len(images))
    offset = len(header) + 16 * len(images)
    entries, blobs = b"", b""
    for size, png in sorted(images.items()):
        side = 0 if size >= 256 else size  # 0 means 256
        entries += struct.pack("<BBBBHHII", side, side, 0, 0, 1, 32, len(png), offset)
        blobs += png
        offset += len(png)
    return header + entries + blobs


def main() -> int:
    from PySide6 import QtGui, QtSvg

    app = QtGui.QGuiApplication.instance() or QtGui.QGuiApplication(sys.argv[:1])  # noqa: F841
    svg = ICONS / "rotvis.svg"
    renderer = QtSvg.QSvgRenderer(str(svg))
    if not renderer.isValid():
        print(f"render_icon: {svg} is not an SVG Qt can draw", file=sys.stderr)
        return 1
    images = {size: render_png(renderer, size) for size in ICO_SIZES}
    (ICONS / "rotvis.png").write_bytes(images[256])
    (ICONS / "rotvis.ico").write_bytes(ico(images))
    print(f"wrote {ICONS / 'rotvis.png'} and {ICONS / 'rotvis.ico'} "
          f"({', '.join(str(s) for s in ICO_SIZES)} px)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
