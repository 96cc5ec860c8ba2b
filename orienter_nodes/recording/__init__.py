"""Recording and replay of the cell's topics as standard rosbag2 bags in MCAP storage.

The ROS-free half of ``orienter bag record|info|play`` and ``orienter_cell --record``:

* ``definitions``: the message definition (``ros2msg`` text with its dependencies) and type hash
  (RIHS01) of a type, read from the ``share/<package>/msg`` files every ROS package installs;
* ``topics``: which topics a recording takes, and the QoS it subscribes and replays with;
* ``bag``: writing, reading and describing a bag through the ``rosbags`` library (no container
  format of our own: ``ros2 bag info/play`` and Foxglove open what it writes);
* ``playback``: when each recorded message is due at a given rate.

Messages stay serialized (CDR) from the subscription to the file and back to the publisher: the
rclpy side (``cli/bag_ros.py``) subscribes and publishes raw bytes.
"""
