"""The stages the rules call, one module per role: each imports only what its
rules need, so that a rule's code version (pqrep.workflow.code_versions) covers exactly
the code it runs."""
import importlib


class lazy:
    """A stage module, imported when a rule first calls it: planning a
    workflow imports no plotting and no numba.  `lazy("figures").curves(...)`
    is `pqrep.workflow.stages.figures.curves(...)`."""

    def __init__(self, name: str):
        self.module = f"{__name__}.{name}"

    def __getattr__(self, attr):
        return stage_function(self.module, attr)


class stage_function:
    """One function of a stage module, by name: calling it imports the module;
    handing it to a worker process (pickling it) sends only the two names, so
    the process that hands it on never imports what the stage needs."""

    def __init__(self, module: str, name: str):
        self.__module__, self.__name__ = module, name

    def __call__(self, *args, **kwargs):
        return getattr(importlib.import_module(self.__module__), self.__name__)(*args, **kwargs)
