"""Hexagonal metamorphic-robot swarm core (hex.md; seed 001, Walter, Welch & Amato).

ROS-free: a straight chain of hexagonal modules reshapes itself into an admissible goal, each
module deciding alone from its own cell, the goal, n, the round number and six contact sensors.
Modules: ``lattice`` (1.1), ``rules`` (1.3), ``admissibility`` (2.4-2.7), ``heuristics``
(4, Section VII design), ``controller`` (3.2-3.8), ``world`` (1.3 enforcement), ``goals``,
``placement`` (2.1), ``simulate`` and ``render``.
"""
