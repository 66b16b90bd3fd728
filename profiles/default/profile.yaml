# Local runs (picked up automatically: this is the workflow's default profile).
cores: all
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
keep-going: false
# the computing rules (run: blocks) run in threads of Snakemake's own process:
# numba and the kernels load once, and the nogil kernels run in parallel
force-use-threads: true
# the ILP scheduler solves a PuLP/CBC problem at every round: seconds lost per
# hundred jobs here; on a 2-core machine the greedy choice is as good
scheduler: greedy
