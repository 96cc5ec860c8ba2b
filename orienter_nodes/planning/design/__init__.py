"""Tools for the cell designer, free of ROS: what a part's diameter function says about it.

* ``orientation_classes``: every orientation's class by the sign table and the grasp-quality
  metric of the stable ones (Rao 1993, Secs. 1.4.2-1.4.3);
* ``diameter_data``: a diameter function given by its breakpoints and values, its validity
  (Theorem 3) and its recovery from ANGLES and PARTIALS (App. A.3, Eq. A.6);
* ``consistent_parts``: polygons with a given diameter function (the central symmetrisation of
  Theorem 3, the constructions of Theorem 5).
"""
