"""Planar geometry of parts, free of ROS imports.

* ``hull``: validated convex hull of an outline (a rigid part between jaws acts as its hull,
  Rao 1993, Sec. 1.4, assumption 2).
* ``diameter``: the exact diameter (width) function as piecewise sinusoids (Rao 1993,
  Sec. 1.4.1).
* ``shapes``: the default part set and random convex polygons.
* ``angles`` and ``tolerances``: angle wrapping and the named numerical tolerances.
"""
