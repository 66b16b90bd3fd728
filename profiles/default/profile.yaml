# Local runs (picked up automatically: this is the workflow's default profile).
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
keep-going: false
# the rules with run: blocks (the learning runs, the tables, the paper's and
# the families' figures, the claims, the article) run in threads of
# Snakemake's own process, which hand their stages to as many worker
# processes as cores (pqrep.workflow.stages.workers): numba and the kernels
# load once a worker, and no job's Python waits on another's or on
# Snakemake's; the script: rules are processes of their own
force-use-threads: true
# the ILP scheduler solves a PuLP/CBC problem at every round: seconds lost per
# hundred jobs here; on a 2-core machine the greedy choice is as good
scheduler: greedy
# each scheduling round looks at every ready job (its params reset, its inputs'
# sizes read, the greedy choice made): with a sweep's hundreds or thousands of
# ready learning jobs that made the main thread the bottleneck, holding
# Python's lock against the jobs (docs/performance.md).  Choosing among 16
# ready jobs drawn at random keeps 2 cores (or many) busy; which job runs
# first changes nothing in any result.
scheduler-subsample: 16
