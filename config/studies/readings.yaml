# The reading search (docs/method.md, Readings): the choices the paper's text
# leaves open or states, each a decision whose options set config paths (or,
# for a measure, name the metric read); 3 x 2 x 4 x 2 x 2 x 2 x 2 x 3 x 2
# = 2,304 readings over 96 PQ and 96 Q(lambda) run settings per regime and
# seed (a decision a learner ignores shares its runs).  The first option of
# each decision is the default reading (`spec`), config/config.yaml's: the
# paper's stated option wherever its text states one (`stated` below), this
# replication's choice where the text is silent.  Each claim is counted over
# the decisions its verdict reads (claim 1, PQ's learned share:
# 3 x 2 x 4 x 2 x 2 = 96 readings; claim 3: 1,152; claim 4: 768).
study: readings
readings:
  decisions:
    gamma:
      "0.9": {gamma: 0.9}
      "0.95": {gamma: 0.95}
      "0.99": {gamma: 0.99}
    alpha:
      "0.5": {learners.pq.alpha: 0.5, learners.qlambda.alpha: 0.5}
      "1.0": {learners.pq.alpha: 1.0, learners.qlambda.alpha: 1.0}
    beta:
      "0.2": {learners.pq.beta: 0.2}
      "0.1": {learners.pq.beta: 0.1}
      "0.05": {learners.pq.beta: 0.05}
      "0.02": {learners.pq.beta: 0.02}
    explore:
      others: {regimes.self.explore: others, regimes.directed.explore: others}
      any: {regimes.self.explore: any, regimes.directed.explore: any}
    start:
      ground: {task.start: ground}
      states: {task.start: states}
    trace:
      watkins: {learners.qlambda.naive: false}
      naive: {learners.qlambda.naive: true}
    lambda:
      "0.9": {learners.qlambda.lambda: 0.9}
      "1.0": {learners.qlambda.lambda: 1.0}
  measures:
    error: {q: value_error, v: value_error_v, greedy: value_error_greedy}
    semi: {exceeds: acc_semi, at_least: acc_semi_at_least}
  exclude: []
  # The options the paper's text states (section 3): the value error's formula
  # |Q_learned - Q_truth| / Q_truth (q over every non-failed pair, greedy at the
  # greedy action; v is the error of V, not that formula); "other actions are
  # randomly selected" with probability epsilon (others); "started at a random
  # location in a 5m x 5m playing ground" (ground); Watkins's Q(lambda), which
  # cuts its traces after an exploratory action (watkins); semi-optimal actions
  # "whose Q values exceeded 90% of that of the optimal actions" (exceeds, the
  # strict test; at_least, >=, is not the text's words).  gamma, alpha, beta
  # and lambda the paper never gives: every option is a reading of it.
  stated:
    explore: [others]
    start: [ground]
    trace: [watkins]
    error: [q, greedy]
    semi: [exceeds]
