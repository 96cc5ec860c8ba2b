"""Hexagonal metamorphic-robot swarm core (Walter, Welch & Amato, *Distributed reconfiguration of
hexagonal metamorphic robots*).

ROS-free: a straight chain of hexagonal modules reshapes itself into an admissible goal, each
module deciding alone from its own cell, the goal, n, the round number and six contact sensors.
Modules, bottom up:

* ``lattice`` (Sec. IV-A) and ``rules`` (the movement rules of Sec. IV-B);
* ``canonical``: the frame of Sec. V-A and goal validation in it; ``heuristics``: this project's
  Find Path heuristics (the look-ahead ones included); ``admissibility`` (Sec. V-B);
  ``goals``: goal generators;
* ``controller``: one module's program (our reading of Sec. VI); ``world``: occupancy and the
  enforcement of Sec. IV-B; ``placement``: any placement onto the frame of Sec. V-A;
* ``run``: one reconfiguration run (stepping, stopping rules, move log), driven by ``simulate``
  in process and by the ROS ``hex_world`` node; ``placed_goal``: a caller's goal made ready for a
  run or refused; ``render``: ASCII frames and contact sheets; ``animation``: the animated GIF.
"""
