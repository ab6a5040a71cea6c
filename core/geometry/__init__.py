"""Geometry below every procedure: camera models, targets, rigid motions and axes, PnP,
circle fits, the circle-centre bias, covariances.
"""
