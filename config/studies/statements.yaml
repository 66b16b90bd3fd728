# The paper's other testable statements (docs/method.md, "Claims", 14 to 19),
# the diagnosis of claim 2, and every claim of the paper again over 30 seeds.
# Every parameter not named here is config/config.yaml's (the paper's
# reading).  Claims 14, 18 and 19 read the paper variant's runs; 15, 16
# and 17 compare the variants named under `claims:` below (17: the beta
# family of config/config.yaml).
study: statements
ablations:
  convergence:      # claim 15, "guaranteed to converge to the optimum": 16 times the paper's 5,120 episodes
    algos: [pq, qlambda]
    variants:
      long:
        run.episodes: 81920
        run.checkpoints: [10, 20, 40, 80, 160, 320, 640, 1280, 2560, 5120, 10240, 20480, 40960, 81920]
  teacher:          # claim 16, "the correctness of the teacher was not required"
    algos: [pq, qlambda]
    regimes: [directed]
    variants:
      teacher_wrong_0.2: {regimes.directed.teacher_error: 0.2}   # wrong at a fifth of the states
      teacher_wrong_0.5: {regimes.directed.teacher_error: 0.5}   # wrong at half of them
      teacher_random: {regimes.directed.teacher: random}         # a teacher that knows nothing
  qlambda_diagnosis:  # claim 2: what it would take for Q(lambda) to learn half the states by 1,000 episodes
    outside_text: true  # every variant departs from the paper's text
    algos: [qlambda]
    regimes: [self]
    metrics: [pct_learned, value_error, acc_optimal]
    variants:
      ql_failure_stays: {task.failure: stay}                  # failing does not end the episode
      ql_epsilon_0.4: {regimes.self.epsilon: 0.4}             # explores less than the paper's 0.8
      ql_epsilon_0.1: {regimes.self.epsilon: 0.1}
      ql_no_cut: {learners.qlambda.naive: true}               # traces never cut
      ql_lambda_1: {learners.qlambda.lambda: 1.0}
      ql_stays_epsilon_0.1: {task.failure: stay, regimes.self.epsilon: 0.1}
  seeds:            # every claim that reads the paper variant, judged again over 30 seeds
    algos: [pq, qlambda]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19,
            20, 21, 22, 23, 24, 25, 26, 27, 28, 29]
    figures: false
    variants:
      seeds_30: {}
more_seeds: seeds_30  # results/tables/claims_seeds.csv: claims 1-6, 14, 18, 19 over its seeds
claims:
  15: {variant: long}
  17: {variants: [beta_0.1, beta_0.33, beta_0.5]}  # config/config.yaml's beta family
  16: {variants: [teacher_wrong_0.2, teacher_wrong_0.5, teacher_random]}
