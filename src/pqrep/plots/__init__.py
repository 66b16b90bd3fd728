"""Plotting: one module per kind of figure over a shared style."""
