# Shared by the .smk files: a stage function by name, its code version, and
# the report's captions and labels.
import re

from pqrep.workflow import code_versions
from pqrep.workflow.stages import stage_function
from pqrep.workflow.stages.jobs import run_stage  # noqa: F401  (the rules' run: blocks)

PAPER_FIGURES = "Figures of the paper"


def stage(module, function):
    """pqrep.workflow.stages.<module>.<function>, imported when a job first calls it."""
    return stage_function(f"pqrep.workflow.stages.{module}", function)


def code(module):
    """A stage module's code version: the hash of what it imports within pqrep
    (an edit of that code reruns the rule's jobs)."""
    return code_versions.version(f"pqrep.workflow.stages.{module}")


def one_of(names):
    """A wildcard constraint matching exactly `names` (none: nothing)."""
    return "|".join(re.escape(n) for n in names) or "(?!)"


def figure_labels(fig, title):
    """The report lists figures by their labels, sorted as text: 04, 05, 06a, ... 10."""
    number = fig.removeprefix("fig")
    return {"figure": number.zfill(2 + number[-1].isalpha()), "caption": title}


def family_report(path, caption, shows):
    """A family's output in the report: under its study, in its own subcategory."""
    return report(path, caption=f"../report/{caption}", category=lambda w: f"Study {PLAN.families[w.family].study}",
                  subcategory="{family}", labels={"shows": shows})


# What `snakemake` makes (its default target, `all`): each .smk file names
# the jobs the plan asks for right after the rule that runs them (the values
# of its wildcards); the manifest reads the provenance record of each.
MADE = []


def made(rule, zip_wildcards=False, **wildcards):
    """The jobs the plan asks of this rule, by the values of its wildcards, each
    a list (zipped, one job per position, with zip_wildcards; else their product)."""
    MADE.append((rule, zip_wildcards, wildcards))


def made_files(key=None):
    """The outputs of every job named by made() (key: only that output of each)."""
    out = []
    for rule, zipped, wildcards in MADE:
        patterns = rule.output if key is None else [rule.output[key]]
        out += expand(patterns, zip, **wildcards) if zipped else expand(patterns, **wildcards)
    return out
