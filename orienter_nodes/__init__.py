"""orienter: ROS 2 node suite for a robotic parts-feeding cell.

Pure algorithm subpackages (no ROS imports): ``geometry``, ``planning``, ``sim``, ``swarm``,
``vision``.  ROS glue lives in ``nodes`` (thin rclpy nodes) and in the orchestrator and CLI.
"""

__version__ = '0.1.0'
