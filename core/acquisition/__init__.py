"""Taking images on a rig: the protocols a motion controller and a camera meet (drivers
live in devices/), acquisition sequences, the rig's hardware configuration.
"""
