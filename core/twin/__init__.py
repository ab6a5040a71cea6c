"""The digital twin: a simulated rig that renders what its cameras see.

A simulated camera (a `core.geometry.camera.CameraModel`) looks at a planar calibration target
(a `core.geometry.targets.Target`) in a known pose; `render.Renderer` produces the greyscale
image that camera would record, with exact lens distortion, anti-aliasing, blur and
noise, and `poses.board_views` proposes the board poses a calibration operator would
show it. Because every point's true position is known, the twin measures how well
detection and calibration recover the truth.
"""
