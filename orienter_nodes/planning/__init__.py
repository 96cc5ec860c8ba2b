"""Planners on top of ``orienter_nodes.geometry``, free of ROS imports.

* ``squeeze``: the squeeze transfer function Gamma and its steps (rao.md 1.3).
* ``symmetry``: exact rotational symmetry and the squeeze period (rao.md 3, E12).
* ``orient``: Goldberg's Algorithm A with plan recovery (rao.md 3.1, eq. 3.1).
"""
