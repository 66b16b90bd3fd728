# The full replication of PQ-learning (Zhu & Levinson): every parameter of
# docs/method.md.  "(paper)" marks the paper's own values; the others are our
# choices, each explained in docs/replication.md.  Validated against
# workflow/schemas/config.schema.yaml at the start of every run.

task:
  d_bin: 5          # cm (paper: 5 cm resolution); must divide 500
  theta_bin: 1      # degrees (paper: 1 degree); must divide 100
  max_steps: 1000   # an episode is cut after this many steps
  slip: 0           # probability of performing one of the other three actions (noise)
  start: states     # states: uniform over the non-terminal states; ground: robot and goal uniform on the ground (docs/method.md, Readings)

ground_truth:
  require_positive: true  # refuse a noise-free task with a non-terminal V* <= 0 (docs/method.md, Ground truth)

gamma: 0.9          # discount rate, ground truth and learners

learners:
  pq:               # also the parameters of pq_sp and pq_tp
    alpha: 0.5
    beta: 0.2       # reducing factor 1 - min(1, beta * distance in bins)
    threshold: 0.001
    spatial: true
    temporal: true
  qlambda:          # also q, one-step Q-learning, with lambda = 0
    alpha: 0.5
    lambda: 0.9
    trace: replacing  # replacing | accumulating
    naive: false      # true: traces never cut after exploratory actions
  dyna_q:
    alpha: 0.5
    n: 10           # planning updates per real step
  psweep:
    alpha: 0.5
    n: 10           # backups per real step; .inf: until the queue is empty
    threshold: 0.001

regimes:
  self:
    epsilon: 0.8    # (paper)
    explore: others # with probability epsilon one of the other three actions (or any of the four: docs/method.md, Readings)
  directed:
    epsilon: 0.4    # (paper)
    explore: others

run:
  algos: [pq, qlambda]
  regimes: [self, directed]
  seeds: [0, 1, 2, 3, 4]            # (paper: five repeated experiments)
  episodes: 5120
  checkpoints: [10, 20, 40, 80, 160, 320, 640, 1280, 2560, 5120]

maps:               # figure 6
  seed: 0
  self_episode: 5120    # (paper, 6a)
  directed_episode: 160 # (paper, 6b)

bootstrap:          # the 95% interval over seeds in summary.csv
  confidence: 0.95
  resamples: 10000
  method: percentile
  seed: 0

# The paper's own ablations.  Each family becomes one comparison figure and
# table, drawn beside the paper variant's own runs of the same learners (so
# beta 0.2, the paper's value, and PQ with both propagations are not run
# twice).  Each variant overrides parameters by dotted path and gets its own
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
    variants:
      switches: {}
