"""Judging: the claims' rules (the paper's and those beyond it), the standard tasks' verdicts, and the reading search's judge."""
