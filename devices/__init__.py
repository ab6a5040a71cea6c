"""rotvis devices: turntable, translation-stage and camera drivers.

Drivers implement the small protocols that `core` defines, so that acquisition in
`core` drives any of them without importing a driver. Nothing here imports Qt.
"""
