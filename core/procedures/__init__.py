"""The calibration procedures' mathematics: intrinsics, the rig and the registration, the
axes, the optical-centre offset, localization, alignment, and the planners. Nothing here
reads or writes a calibration file.
"""
