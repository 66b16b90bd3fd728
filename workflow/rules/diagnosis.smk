# Why Q(λ) learns so few states (claims 2 and 3): the paper variant's episodes,
# their outcomes, the states visited and Q(λ)'s trace cuts; the value errors
# over the states both learners learned; the variants outside the paper's
# text beside the paper's Q(λ).  And the paper's claims over more seeds.
from pqrep.workflow.stages.jobs import run_stage

R = PLAN.rules["diagnosis"]


rule diagnosis:
    # light: on a cluster it runs on the submitting node
    localrule: True
    input:
        **R.inputs,
    output:
        **record_outputs(R),
    params:
        spec=PLAN.diagnosis_spec(),
        code=R.code,
    log:
        R.log,
    benchmark:
        R.benchmark
    run:
        run_stage(rule, input, output, params, wildcards, log, PLAN.rules[rule].call, input.summary,
                  input.truth, params.spec, output)


if PLAN.more_seeds:
    R = PLAN.rules["claims_seeds"]

    rule claims_seeds:
        # light: on a cluster it runs on the submitting node
        localrule: True
        input:
            **R.inputs,
        output:
            **record_outputs(R),
        params:
            variant=PLAN.more_seeds,
            states=PLAN.states,
            code=R.code,
        log:
            R.log,
        benchmark:
            R.benchmark
        run:
            run_stage(rule, input, output, params, wildcards, log, PLAN.rules[rule].call, input.summary,
                      input.claims, params.variant, params.states, output)
