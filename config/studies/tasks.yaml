# Is PQ a general method?  The same learners on standard tasks of the field,
# built from gymnasium's own tables (pqrep/tasks/standard.py), each in a
# family of its own, both regimes, five seeds, its own episode budget, beside
# the paper's robot (the family tasks_robot: the same five learners on it).
# Every task discounts by 0.99 (gymnasium's usual; at 0.9 MountainCar's
# values are so flat that a policy that never arrives is within 5% of the
# optimum) and allows values <= 0 (CliffWalking, Taxi and MountainCar cost -1
# a step: the first of the paper's three assumptions, negative rewards only at
# the end of failed episodes, fails there, and they are run anyway).  Claims
# 12 and 13 judge these families.
study: tasks
ablations:
  tasks_robot:  # the paper's robot, with every learner as on the tasks below
    <<: &every_learner  # each task's family: these keys (YAML's merge key)
      algos: [pq, qlambda, q, dyna_q, psweep]
      reference: []
      metrics: [pct_learned, value_error, acc_semi, return_gap]
      compute_metric: return_gap
    variants:
      robot: {}  # the paper's settings: its runs are the paper's and the baselines family's
  tasks_frozenlake:  # FrozenLake-v1 8x8, not slippery
    <<: *every_learner
    variants:
      frozenlake:
        task.name: frozenlake
        task.max_steps: 200
        gamma: 0.99
        ground_truth.require_positive: false
        run.episodes: 2000
        run.checkpoints: [10, 20, 50, 100, 200, 300, 500, 1000, 1500, 2000]
  tasks_frozenlake_slippery:  # FrozenLake-v1 8x8, slippery
    <<: *every_learner
    variants:
      frozenlake_slippery:
        task.name: frozenlake
        task.slippery: true
        task.max_steps: 200
        gamma: 0.99
        ground_truth.require_positive: false
        run.episodes: 4000
        run.checkpoints: [10, 20, 50, 100, 200, 500, 1000, 2000, 3000, 4000]
  tasks_cliffwalking:  # CliffWalking-v1: every reward a cost
    <<: *every_learner
    variants:
      cliffwalking:
        task.name: cliffwalking
        task.max_steps: 200
        gamma: 0.99
        ground_truth.require_positive: false
        run.episodes: 500
        run.checkpoints: [5, 10, 20, 30, 50, 100, 200, 300, 400, 500]
  tasks_taxi:  # Taxi-v4: 20 layers of 5 x 5
    <<: *every_learner
    variants:
      taxi:
        task.name: taxi
        task.max_steps: 200
        gamma: 0.99
        ground_truth.require_positive: false
        run.episodes: 2000
        run.checkpoints: [10, 20, 50, 100, 200, 300, 500, 1000, 1500, 2000]
  tasks_mountaincar:  # MountainCar-v0 on 90 x 70 bins
    <<: *every_learner
    variants:
      mountaincar:
        task.name: mountaincar
        task.position_bin: 0.02
        task.velocity_bin: 0.002
        task.max_steps: 1000
        gamma: 0.99
        ground_truth.require_positive: false
        run.episodes: 1000
        run.checkpoints: [5, 10, 20, 50, 100, 200, 300, 500, 750, 1000]
# the claims beyond the paper this study judges (on every task above)
claims:
  12: {}   # PQ beats the best baseline per episode
  13: {}   # ... and per backup
