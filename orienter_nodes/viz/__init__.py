"""Plots (matplotlib, Agg backend) of the core functions; import only where a plot is wanted."""
