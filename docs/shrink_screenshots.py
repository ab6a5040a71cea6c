"""The application's screenshots made small for the manual: `python
docs/shrink_screenshots.py SOURCE DEST` takes SOURCE/LANGUAGE/*.png (as `rotvis gui
--screenshot DIR --every-page` writes them) into DEST/LANGUAGE/, each at most
`WIDTH_PX` wide (OpenCV's area interpolation) and quantized to a palette of at most 256
colours (Pillow), fewer where a picture stays over `MOST_BYTES`."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import cv2
from PIL import Image

WIDTH_PX = 1000  # the manual's column is about 800 px: a shot stays legible when enlarged
MOST_BYTES = 150_000
COLOURS = (256, 128, 64, 32)


def shrunk(path: Path) -> bytes:
    """The PNG at `path`, downscaled and quantized, as the bytes of a PNG."""
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise SystemExit(f"{path}: not an image")
    height, width = image.shape[:2]
    scale = min(1.0, WIDTH_PX / width)
    while True:
        if scale < 1.0:
            small = cv2.resize(image, (round(width * scale), round(height * scale)),
                               interpolation=cv2.INTER_AREA)
        else:
            small = image
        rgb = Image.fromarray(cv2.cvtColor(small, cv2.COLOR_BGR2RGB))
        for colours in COLOURS:
            palette = rgb.quantize(colors=colours, method=Image.Quantize.MEDIANCUT,
                                   dither=Image.Dither.NONE)
            out = io.BytesIO()
            palette.save(out, format="PNG", optimize=True)
            if out.tell() <= MOST_BYTES:
                return out.getvalue()
        scale *= 0.85  # still too large at 32 colours: smaller


def main(source: Path, dest: Path) -> None:
    total = 0
    for language in sorted(p for p in source.iterdir() if p.is_dir()):
        target = dest / language.name
        target.mkdir(parents=True, exist_ok=True)
        for old in target.glob("*.png"):
            old.unlink()
        for path in sorted(language.glob("*.png")):
            data = shrunk(path)
            (target / path.name).write_bytes(data)
            total += len(data)
            print(f"{language.name}/{path.name}: {path.stat().st_size // 1000} kB -> "
                  f"{len(data) // 1000} kB")
    print(f"total {total / 1e6:.2f} MB")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit("usage: python docs/shrink_screenshots.py SOURCE DEST")
    main(Path(sys.argv[1]), Path(sys.argv[2]))
