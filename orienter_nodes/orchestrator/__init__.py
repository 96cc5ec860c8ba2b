"""The cell orchestrator: starts the nodes as processes, supervises them, runs scenarios.

No launch files: ``orienter_cell`` (``main.py``) reads ``config/cell.yaml``, starts every node
listed there in its own process on one ROS domain (``process.py``, ``supervisor.py``), waits until
their services are up, runs the scenarios (``scenarios/``) through the real interfaces and prints a
report. Ctrl-C or the end of the run stops everything cleanly; a child that dies is reported with
its name, exit code and last log lines.
"""
