"""Errors shared by the core and the nodes."""


class InputError(ValueError):
    """A request the core cannot act on; the message is meant for a person to read."""
