"""Planners on top of ``orienter_nodes.geometry``, free of ROS imports.

* ``squeeze``: the squeeze transfer function Gamma and its steps (Rao 1993, Sec. 1.4.1).
* ``symmetry``: exact rotational symmetry and the squeeze period (Rao 1993, Ch. 3 intro).
* ``orient``: Goldberg's Algorithm A with plan recovery (Goldberg 1993; Rao 1993, Sec. 3.1.1,
  Eq. 3.1).
* ``fast_plan``: the same plan in one compiled call (``_squeeze_kernel``), for the service.
* ``step_ramp``, ``algorithm_a_prime``, ``push_grasp``: step-ramp transfer functions of curved
  parts, Algorithm A' and push-grasp plans (Rao 1993, Secs. 3.2-3.4).
* ``recognition``: recognising a part from jaw widths (Rao 1993, Sec. 2.2).
* ``registration``, ``rod_mark``, ``two_axis``: registration marks and the two-axis grasp
  (Rao 1993, Sec. 3.6, App. B).
"""
