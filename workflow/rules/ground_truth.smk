# Policy iteration on the known transition table, per variant (equation 2
# of the paper; docs/method.md, Ground truth).  Cacheable between workflows
# (`--cache`, SNAKEMAKE_OUTPUT_CACHE): the key is the task, gamma and code,
# not the variant's name.  Its .npz carries its own parameters, so it needs no
# separate provenance record, and, cached, no benchmark file (its log has its time).
from pqrep.workflow.runs import truth_task


rule ground_truth:
    output:
        truth="results/ground_truth/{variant}.npz",
    params:
        task=lambda w: truth_task(PLAN.variants[w.variant]["task"]),
        gamma=lambda w: PLAN.variants[w.variant]["gamma"],
        require_positive=lambda w: PLAN.variants[w.variant]["ground_truth"]["require_positive"],
        code=code("truth"),
    cache: "omit-software"
    # first: every variant's runs wait on it, the largest grids the longest
    priority: 1
    # no benchmark: Snakemake refuses one for a rule cached between workflows
    log:
        "logs/ground_truth/{variant}.log",
    conda:
        "../envs/pqrep.yaml"
    script:
        "../scripts/ground_truth.py"
