# SLURM, through Snakemake's own executor plugin (pip install -e '.[cluster]').
#   snakemake --profile profiles/slurm
# Replace the two placeholders below with your site's values.
executor: slurm
jobs: 100                    # at most this many jobs queued or running at once
latency-wait: 60             # shared file systems can be slow to show new files
# the first status check (sacct) this many seconds after a submission, then
# 10 s later each round in which nothing finished, up to 180 s (the plugin's
# back-off).  Measured on a one-node SLURM (tests/slurm/one_node.sh): a
# ground-truth job takes 8 s from sbatch to its end, Snakemake's own start
# inside the job most of it; the plugin's default of 40 s left the queue idle
# for 30 s after each one (README, "Running on a SLURM cluster").
slurm-init-seconds-before-status-checks: 10
# job states from squeue, not sacct: sacct reports a job cancelled with
# scancel as "CANCELLED by <uid>", which the plugin (2.8.0) does not take for
# a failure, and the workflow then waits for it forever (seen on the one-node
# SLURM); squeue reports "CANCELLED".  squeue knows a finished job for
# MinJobAge seconds (default 300), longer than the plugin's longest wait
# between checks (180 s).
slurm-status-command: squeue
rerun-incomplete: true
printshellcmds: true
# between-workflow cache of the ground truths: add --cache and set
# SNAKEMAKE_OUTPUT_CACHE to a folder every node can read (see README)

# Sized from this workflow's measurements on the paper's configuration
# (10,000 states, 5,120 episodes; 2-core machine): a learn job peaks at 180 MB
# resident and runs 1-2 s (numba start-up included); a ground truth 0.1 s and
# 120 MB (a learn job also writes its run's metrics).  The margins cover 16x finer grids (the scale family's
# scale study: the PQ queue and snapshots grow with the number of states).
default-resources:
  slurm_partition: "CHANGE-ME-partition"
  slurm_account: "CHANGE-ME-account"
  runtime: 10                # minutes
  mem_mb: 1000
  cpus_per_task: 1

# A sweep's learn jobs are many and short: each would wait in the queue on its
# own.  Snakemake submits them in group jobs of 20 instead (Snakemake's own
# grouping: independent jobs of one group are batched by group-components),
# so a 10,000-run sweep queues 500 jobs.  Within a group job the runs go in
# layers that fit `resources` (mem_mb is counted per group job, Snakemake's
# default scope): at most 4 learn jobs at once in 16 GB, and as many as the
# submitting machine has cores; the group asks for the widest layer's memory
# and cores and the sum of its layers' runtimes.  Each run is still a process
# of its own inside the group.  Tune the three numbers to your queue.
groups:
  learn: runs
group-components:
  runs: 20
resources:
  mem_mb: 16000

set-resources:
  learn:
    runtime: 30
    mem_mb: 4000
    cpus_per_task: 1
  ground_truth:
    runtime: 10
    mem_mb: 2000
# aggregate, figures, claims, manifest and audit are `localrule: True` in the
# workflow: they run on the submitting node and never wait in the queue.
