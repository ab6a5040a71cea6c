"""rotvis core: calibration mathematics, image sets, calibration files and the digital twin.

Nothing in this package imports Qt; the desktop application and the command line
are thin layers over it. Heavy modules (cv2, scipy) are imported where used.
"""

__version__ = "0.1.0"
