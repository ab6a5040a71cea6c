"""The calibration's steps: each procedure run on an image set over the calibration so
far, its results typed sections with their provenance (one module a step: intrinsics,
rig, axes, offset, localize), the registry that orders them, the batch that chains them,
and the one presentation of every section (`summary`).
"""
