"""The stages the rules call, one module per role: each imports only what its
rules need, so that a rule's code version (pqrep.workflow.code) covers exactly
the code it runs."""
import importlib


class lazy:
    """A stage module, imported when a rule first calls it: planning a
    workflow imports no plotting and no numba.  `lazy("figures").curves(...)`
    is `pqrep.workflow.stages.figures.curves(...)`."""

    def __init__(self, name: str):
        self.module = f"{__name__}.{name}"

    def __getattr__(self, attr):
        return getattr(importlib.import_module(self.module), attr)
