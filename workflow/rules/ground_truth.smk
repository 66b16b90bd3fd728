# SPEC section 2: policy iteration on the known transition table, per variant.
# Cacheable between workflows (`--cache`, SNAKEMAKE_OUTPUT_CACHE): the key is
# the task, gamma and code, not the variant's name, so every sweep on one
# machine or cluster computes each ground truth once.  Its .npz carries its
# own parameters, so it needs no separate provenance record.


rule ground_truth:
    output:
        "results/ground_truth/{variant}.npz",
    params:
        task=lambda w: VARIANTS[w.variant]["task"],
        gamma=lambda w: VARIANTS[w.variant]["gamma"],
        require_positive=lambda w: VARIANTS[w.variant]["ground_truth"]["require_positive"],
        code=CODE["ground_truth"],
    cache: "omit-software"
    # first: every variant's runs wait on it, the largest grids the longest
    priority: 1
    log:
        "logs/ground_truth/{variant}.log",
    run:
        with job(rule, input, output, params, wildcards, log):
            stages.ground_truth(output[0], params.task, params.gamma, params.require_positive,
                                params.code)
