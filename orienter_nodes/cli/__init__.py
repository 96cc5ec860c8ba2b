"""``orienter``: a small stand-in for ``ros2 service call`` / ``ros2 topic echo``."""
