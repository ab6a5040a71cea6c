"""rotvis core: calibration mathematics, image sets, calibration files and the digital twin.

Nothing in this package imports Qt; the desktop application and the command line
are thin layers over it. Heavy modules (cv2, scipy) are imported where used.
"""

import os

__version__ = "0.1.0"

# The largest image rotvis decodes, in pixels, where its camera's size is not known (a
# 100-megapixel grey image takes 100 MB; a PNG of a few kB may say 30000 x 30000, 900 MB).
# OpenCV's own limit (2^30 pixels by default) is read once, when cv2 is imported: set
# here, before any module imports it, it bounds the formats whose size rotvis cannot
# read from the header (core.detection.images.header_size).
MOST_IMAGE_PIXELS = 100_000_000
os.environ.setdefault("OPENCV_IO_MAX_IMAGE_PIXELS", str(MOST_IMAGE_PIXELS))

# One BLAS thread: rotvis's matrices are small (a few hundred columns at most), and
# OpenBLAS's threads, spinning while they wait for work, cost more than they share
# (on 2 cores: an SVD of 176 x 60 took 64 ms of CPU with its threads, 1.8 ms without;
# a cached batch of the twin's rig-and-axes set 38.9 s against 17.6 s). Detection's
# parallelism is its process pool. Read when numpy is first imported: set here, before
# any of rotvis's modules imports it.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

# One OpenCV thread, for the same reason: its parallel loops over rotvis's images spin
# more than they share (the twin's 194 rig-and-axes images at 1224 x 1025, on 2 cores:
# detection took 4.6 s of CPU and 2.9 s of wall time with OpenCV's two threads, 2.3 s
# of both with one). Read when cv2 is first imported.
os.environ.setdefault("OPENCV_FOR_THREADS_NUM", "1")
