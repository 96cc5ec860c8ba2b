"""``orienter``: a small stand-in for ``ros2 service call`` / ``ros2 topic echo``.

``main`` dispatches ``orienter <command> <verb>`` to one module per verb in ``verb/``, as ros2cli
does; ``message_yaml`` converts messages to and from YAML and ``graph`` holds the verbs' hidden
node and their waits for discovery.
"""

EXIT_TIMEOUT = 2
"""Exit status when a service, topic or response did not arrive within the timeout."""
EXIT_BAD_INPUT = 3
"""Exit status when a type name or the YAML values do not fit (``message_yaml.FieldError``)."""
