"""Plots of the core functions; import only where a plot is wanted.

They use matplotlib's object API (``Figure``, no pyplot), so importing them never changes the
user's matplotlib backend.
"""
