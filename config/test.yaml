# A tiny replication for the test suite: a 20 x 20 grid, 80 episodes, two
# seeds, one ablation family.  Run with: snakemake --configfile config/test.yaml
task:
  d_bin: 25
  theta_bin: 5
  max_steps: 200
  # from the paper's ground, this grid's self-learning reaches the goal too
  # rarely in 80 episodes to learn a state: the tests start anywhere on it
  start: states
run:
  seeds: [0, 1]
  episodes: 80
  checkpoints: [10, 20, 40, 80]
maps:
  seed: 0
  self_episode: 80
  directed_episode: 20
bootstrap:
  resamples: 1000
study: test
ablations:
  beta:
    algos: [pq]
    regimes: [directed]
    variants:
      beta_0.1: {learners.pq.beta: 0.1}
      beta_0.5: {learners.pq.beta: 0.5}
  baselines:
    algos: [q, dyna_q, psweep]
    regimes: [directed]
    reference: [pq]
    variants:
      baselines: {}
  noise:
    algos: [pq, qlambda]
    regimes: [directed]
    variants:
      slip_0.1: {task.slip: 0.1}
  continuous:
    algos: [pq]
    regimes: [directed]
    variants:
      continuous: {task.dynamics: continuous}
  scale:
    algos: [pq, qlambda]
    regimes: [directed]
    seeds: [0]
    variants:
      scale_x1: {}
      scale_x2: {task.d_bin: 12.5, task.theta_bin: 2.5, ground_truth.require_positive: false}
claims:
  17: {variants: [beta_0.1, beta_0.5]}
  7: {variant: baselines}
  8: {variant: baselines}
  9: {variant: slip_0.1}
  11: {variants: [scale_x1, scale_x2]}
