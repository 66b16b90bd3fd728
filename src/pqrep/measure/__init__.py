"""Measuring: the metrics of a Q snapshot, the greedy policy's return, aggregation over seeds, cost against the number of states."""
