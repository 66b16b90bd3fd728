"""pqrep: a replication of PQ-learning (Zhu & Levinson)."""
__version__ = "0.1.0"
