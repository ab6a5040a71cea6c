"""Motion-controller drivers (core.acquisition.motion.MotionController): PI GCS 2, GRBL,
and the digital twin's turntable and stage.
"""
