# The full replication of PQ-learning (Zhu & Levinson): every parameter of
# docs/method.md.  Our choices where the paper gives none are explained in
# docs/replication.md.  Validated against
# workflow/schemas/config.schema.yaml at the start of every run.

# Every parameter below is the schema's default (workflow/schemas/config.schema.yaml;
# a learner's: the LEARNER literal of its file, pqrep/learners/<family>.py), so
# this file sets none of them: each is named here, commented, with the
# paper's own value where it gives one.  Set one in a file of your own, or
# with --config, to change it.
#
# task:
#   d_bin              # cm; paper: 5 cm resolution (must divide 500)
#   theta_bin          # degrees; paper: 1 degree (must divide 100)
#   max_steps          # an episode is cut after this many steps
#   slip               # probability of performing one of the other three actions (noise)
#   start              # ground (the paper's "random location in a 5m x 5m playing ground"): robot and
#                      # goal uniform on the ground; states: uniform over the non-terminal states (docs/method.md, Readings)
#   failure            # end (paper): a failing action ends the episode; stay: -1000 and the robot stays, the
#                      # episode goes on (a diagnosis outside the paper; discrete dynamics only)
# ground_truth:
#   require_positive   # refuse a noise-free task with a non-terminal V* <= 0 (docs/method.md, Ground truth)
# gamma                # discount rate, ground truth and learners (the paper gives none)
# learners:
#   pq:                # also the parameters of pq_sp and pq_tp
#     alpha, threshold, spatial, temporal
#     beta             # reducing factor 1 - min(1, beta * distance in bins): this
#                      # replication's default, 0.2 per bin; the paper gives no beta
#   qlambda:           # also q, one-step Q-learning, with lambda = 0
#     alpha, lambda, trace (replacing | accumulating), naive (true: traces never cut after exploratory actions)
#   dyna_q: alpha, n (planning updates per real step)
#   psweep: alpha, threshold, n (backups per real step; .inf: until the queue is empty)
# regimes:
#   self: epsilon      # paper: 0.8
#   directed: epsilon  # paper: 0.4
#   explore            # others: with probability epsilon one of the other three actions (any: of the four; docs/method.md, Readings)
#   directed: teacher  # optimal (pi*, the paper's) or random (an action drawn per state, once a run)
#   directed: teacher_error  # the share of states where the optimal teacher is wrong, once a run (default 0)
# run:
#   algos              # pq and qlambda
#   regimes            # self and directed
#   seeds              # paper: five repeated experiments
#   episodes           # paper: 5,120 (figure 6(a))
#   checkpoints        # doubling from 10 to the last episode
# maps:                # figure 6, from one seed's snapshots
#   self_episode       # paper: 5,120 episodes (6a)
#   directed_episode   # paper: 160 episodes (6b)
# bootstrap:           # the 95% interval over seeds in summary.csv

# The paper's own ablations.  Each family becomes one comparison figure and
# table, drawn beside the paper variant's own runs of the same learners (so
# beta 0.2, this replication's default, and PQ with both propagations are
# not run twice).  Each variant overrides parameters by dotted path and gets its own
# runs and rows in the tables; a run whose setting another variant already
# has is that variant's run, computed once.  Add a family in a file of your
# own to add an ablation: no code to edit (config/README.md).
study: paper
ablations:
  beta:
    algos: [pq]
    variants:
      beta_0.1: {learners.pq.beta: 0.1}
      beta_0.33: {learners.pq.beta: 0.33}
      beta_0.5: {learners.pq.beta: 0.5}
  switches:
    algos: [pq_sp, pq_tp]
    reference: [pq]  # PQ with both propagations, beside each alone
    variants:
      switches: {}
