"""The parts-feeding cell of Rao 1993, Fig. 3.2, as plain Python: belt, hull sensor, controller.

Random parts arrive on a belt; a sensor reads the extreme points of each part's convex hull from
an overhead image; a feeder of pipelined grippers squeezes the part by a plan made on-line for
the measured hull; the orientation the sensor saw is deliberately not used (Rao 1993,
Sec. 3.1, Fig. 3.2).
With a known catalogue the instrumented gripper tells which part it holds instead (Rao 1993,
Ch. 2).  This package holds the models and the per-part state machine; the ROS nodes
``belt``, ``hull_sensor`` and ``cell_controller`` are thin glue over it.

* ``catalogue``: part outlines from the ``parts:`` map of a YAML file;
* ``belt``: arrivals from a mix at a rate, random poses, hand-overs that keep the orientation;
* ``hull_sensing``: render from above with pixel noise, extract the hull's extreme points;
* ``flow``: one part's stages as an explicit state machine, with stage times and one outcome;
* ``verification``: is the final outline where the plan says it is;
* ``plans``: plans cached per part type, and split over the stations;
* ``feeder``: the controller's driver: parts through sense/recognize, plan, stations, verify;
* ``totals``: what a run adds up to (counts, reasons, rate, stage latencies);
* ``simulated``: the whole cell in one process on the simulator, for tests and benchmarks.
"""
