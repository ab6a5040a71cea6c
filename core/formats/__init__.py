"""rotvis's own files besides the calibration: image sets (imageset.yaml), other tools'
formats (export), printable targets (patterns).
"""
