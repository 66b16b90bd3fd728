# Beyond the paper: stronger baselines, compute, noise, continuous dynamics
# and scale, each an ablation family.  Every other parameter is
# config/config.yaml's.  Claims 7 to 11 of the claims table judge these
# families; each claim names below, under `claims:`, the variants it compares.
study: beyond
ablations:
  baselines:        # beyond the paper (docs/method.md, Baselines beyond the paper): model-based learners beside PQ and Q(lambda)
    algos: [q, dyna_q, psweep]
    reference: [pq, qlambda]
    variants:
      baselines: {}
  psweep_inf:       # prioritized sweeping backing up until its queue is empty, as PQ does
    algos: [psweep]
    reference: [pq]
    variants:
      psweep_inf: {learners.psweep.n: .inf}
  noise:            # the paper's own named limit (section 4): transitions that slip
    algos: [pq, qlambda, dyna_q, psweep]
    regimes: [directed]
    variants:
      slip_0.05: {task.slip: 0.05}
      slip_0.1: {task.slip: 0.1}
      slip_0.2: {task.slip: 0.2}
  continuous:       # what the discretisation alone costs: the true (d, theta) evolves, the learner sees its bin
    algos: [pq, qlambda]
    variants:
      continuous: {task.dynamics: continuous}
  scale:            # cost against the number of states: 1, 2 and 4 times the paper's resolution
    algos: [pq, qlambda, q, dyna_q, psweep]
    regimes: [directed]
    seeds: [0, 1, 2]
    variants:
      scale_x1: {}
      scale_x2: {task.d_bin: 2.5, task.theta_bin: 0.5}
      # 200 of the 160,000 states cannot avoid failure (V* <= 0) at this resolution
      scale_x4: {task.d_bin: 1.25, task.theta_bin: 0.25, ground_truth.require_positive: false}
# the claims beyond the paper this study judges, and the variants each compares
claims:
  7: {variant: baselines}     # PQ against prioritized sweeping, per episode
  8: {variant: baselines}     # ... and per backup
  9: {variant: slip_0.1}      # noisy transitions
  10: {variant: continuous}   # continuous dynamics seen through the grid
  11: {variants: [scale_x1, scale_x2, scale_x4]}  # cost against the number of states
