"""Planar geometry of parts, free of ROS imports.

* ``hull``: validated convex hull of an outline (a rigid part between jaws acts as its hull,
  Rao 1993, Sec. 1.4, assumption 2).
* ``diameter``: the exact diameter (width) function as piecewise sinusoids (Rao 1993,
  Sec. 1.4.1).
* ``shapes``: the default part set and random convex polygons.
* ``gp_part``, ``gp_hull``, ``gp_diameter``, ``gp_shapes``: curved (GP) parts of segments and
  arcs given by DXF bulges, their exact hull, diameter and radius functions with flat regions
  (Rao 1993, Secs. 3.3-3.4), and example parts.
* ``angles`` and ``tolerances``: angle wrapping and the named numerical tolerances.
"""
