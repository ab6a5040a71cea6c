"""Finding a target's points: in one grey image (points), and in image files, many at a
time on a process pool with a cache (images).
"""
