# SPEC section 2: policy iteration on the known transition table, per variant.


rule ground_truth:
    output:
        truth="results/ground_truth/{variant}.npz",
        prov=prov("results/ground_truth/{variant}.npz"),
    params:
        task=lambda w: VARIANTS[w.variant]["task"],
        gamma=lambda w: VARIANTS[w.variant]["gamma"],
        code=CODE["ground_truth"],
    log:
        "logs/ground_truth/{variant}.log",
    conda:
        ENV
    script:
        "../scripts/ground_truth.py"
