# The configuration of a replication (config/config.yaml).  Validated at the
# start of every workflow run and by the `pqrep` console script; the defaults
# below are filled in.  Every value is explained in docs/method.md.
$schema: "https://json-schema.org/draft/2020-12/schema"
type: object
additionalProperties: false
$defs:
  algo: {enum: []}  # every algo the learners declare (pqrep.learners.registry fills it in)
  metric: {enum: []}  # every metric a run's table holds (pqrep.measure.metrics.METRICS fills it in)
  regime: {enum: []}  # the regimes (pqrep.learners.params.REGIMES fills it in; `regimes:` below holds their defaults)
properties:
  task:
    description: the task; the robot of docs/method.md, The task unless `name` says another
    type: object
    additionalProperties: false
    default: {}
    properties:
      name: {type: string, description: "robot (the default), frozenlake, cliffwalking, taxi or mountaincar (pqrep.tasks.standard)"}
      slippery: {type: boolean, description: "frozenlake: its is_slippery"}
      position_bin: {type: number, exclusiveMinimum: 0, description: "mountaincar: position bin; must divide 1.8"}
      velocity_bin: {type: number, exclusiveMinimum: 0, description: "mountaincar: velocity bin; must divide 0.14"}
      d_bin: {type: number, exclusiveMinimum: 0, default: 5, description: "distance bin in cm; must divide 500"}
      theta_bin: {type: number, exclusiveMinimum: 0, default: 1, description: "angle bin in degrees; must divide 100"}
      max_steps: {type: integer, minimum: 1, default: 1000, description: "an episode is cut after this many steps"}
      dynamics: {enum: [discrete, continuous], default: discrete, description: "continuous: the true (d, theta) evolves, the learner sees its bin"}
      slip: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0, description: "probability that the robot performs one of the other three actions"}
      start: {enum: [ground, states], default: ground, description: "start states: robot and goal uniform on the 5 m x 5 m ground, the paper's text (docs/method.md, The task), or uniform over the non-terminal states (docs/method.md, Readings)"}
      failure: {enum: [end, stay], default: end, description: "end: a failing action ends the episode (the paper); stay: it gives -1000 and the robot stays where it was, the episode goes on (a diagnosis outside the paper; discrete robot only; docs/method.md, The task)"}
  ground_truth:
    description: the ground truth of docs/method.md, Ground truth
    type: object
    additionalProperties: false
    default: {}
    properties:
      require_positive: {type: boolean, default: true, description: "refuse a noise-free task with a non-terminal state whose V* <= 0 (the paper's second assumption); finer grids than the paper's have such doomed states"}
  gamma: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.9, description: "discount rate, ground truth and learners"}
  learner_files:
    description: "learners outside pqrep: files that declare a LEARNER as pqrep/learners/*.py do, absolute or relative to the working directory (docs/design.md, A learner)"
    type: array
    uniqueItems: true
    default: []
    items: {type: string}
  learners:
    description: "one block per learner family; its parameters, defaults and bounds are those its file declares (pqrep.learners.registry fills them in)"
    type: object
    additionalProperties: false
    default: {}
    properties: {}
  regimes:
    type: object
    additionalProperties: false
    default: {}
    properties:
      self:
        type: object
        additionalProperties: false
        default: {}
        properties:
          epsilon: {type: number, minimum: 0, maximum: 1, default: 0.8}
          explore: {enum: [others, any], default: others, description: "exploring, one of the three actions other than the greedy one, or of all four (docs/method.md, Readings)"}
      directed:
        type: object
        additionalProperties: false
        default: {}
        properties:
          epsilon: {type: number, minimum: 0, maximum: 1, default: 0.4}
          explore: {enum: [others, any], default: others, description: "exploring, one of the three actions other than the teacher's, or of all four (docs/method.md, Readings)"}
          teacher: {enum: [optimal, random], default: optimal, description: "optimal: pi* of the ground truth (wrong at a share teacher_error of the states); random: an action drawn uniformly for each state, once for the run (teacher_error ignored) (docs/method.md, Regimes)"}
          teacher_error: {type: number, minimum: 0, maximum: 1, default: 0, description: "probability that the optimal teacher's action at a non-terminal state is, for the whole run, one of the three others (docs/method.md, Regimes)"}
  run:
    type: object
    additionalProperties: false
    default: {}
    properties:
      algos:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/algo"}
        # the paper's two learners, pqrep.judge.paper.PAPER_ALGOS (tests/test_config.py checks them)
        default: [pq, qlambda]
      regimes:
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/regime"}
        default: [self, directed]
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [0, 1, 2, 3, 4]
      episodes: {type: integer, minimum: 1, default: 5120}
      checkpoints:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}
        default: [10, 20, 40, 80, 160, 320, 640, 1280, 2560, 5120]
  maps:
    description: figure 6, drawn from one seed's snapshots
    type: object
    additionalProperties: false
    default: {}
    properties:
      seed: {type: integer, minimum: 0, default: 0}
      self_episode: {type: integer, minimum: 1, default: 5120}
      directed_episode: {type: integer, minimum: 1, default: 160}
  bootstrap:
    description: the 95% confidence interval over seeds (scipy.stats.bootstrap)
    type: object
    additionalProperties: false
    default: {}
    properties:
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.95}
      resamples: {type: integer, minimum: 100, default: 10000}
      method: {enum: [percentile, basic, BCa], default: percentile}
      seed: {type: integer, minimum: 0, default: 0}
  readings:
    description: "a reading search (docs/method.md, Readings): decisions with named options, each option the config paths it sets; see pqrep.workflow.readings"
    type: object
    additionalProperties: false
    required: [decisions]
    properties:
      study:
        description: "the study the search belongs to (set from the file that declares it)"
        type: string
      decisions:
        type: object
        additionalProperties: {type: object, additionalProperties: {type: object}}
      measures:
        type: object
        additionalProperties: {type: object, additionalProperties: {$ref: "#/$defs/metric"}}
      exclude:
        type: array
        items: {type: object}
      stated:
        description: "decision -> the options the paper's text states (readings consistent with the text take only these); a decision not named is left open by the paper"
        type: object
        additionalProperties: {type: array, minItems: 1, items: {type: string}}
  claims:
    # the ids in words (this file cannot read judge.claims: tests/test_config.py checks them against it)
    description: "the claims that compare variants of the config's studies (7 to 13 beyond the paper, 15 to 17 of the paper's other statements), each with the variants it compares"
    type: object
    default: {}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        variant: {type: string}
        variants: {type: array, minItems: 2, uniqueItems: true, items: {type: string}}
  more_seeds: {type: string, description: "a variant with the paper's settings and more seeds: the claims that read the paper variant are judged again over its seeds (results/tables/claims_seeds.csv)"}
  study: {type: string, description: "the name of the study this file's families and reading search belong to (default: the file's name)"}
  audit_rerun: {type: integer, minimum: 0, default: 2, description: "runs that `snakemake audit` recomputes from scratch"}
  ablations:
    description: "families of variants; each variant overrides parameters by dotted path"
    type: object
    default: {}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [variants]
      properties:
        study:
          description: "the study the family belongs to (set from the file that declares it)"
          type: string
        figures:
          description: "draw the family's comparison figures and table (the reading search's run settings: no)"
          type: boolean
          default: true
        outside_text:
          description: "its variants depart from the paper's text on purpose (a diagnosis): labelled so in the figures and the diagnosis table"
          type: boolean
          default: false
        algos:
          type: array
          minItems: 1
          uniqueItems: true
          items: {$ref: "#/$defs/algo"}
        regimes:
          type: array
          minItems: 1
          uniqueItems: true
          items: {$ref: "#/$defs/regime"}
        seeds:
          description: "the family's seeds (default: run.seeds)"
          type: array
          minItems: 1
          uniqueItems: true
          items: {type: integer, minimum: 0}
        reference:
          description: "learners of the paper variant (run.algos) whose paper runs are drawn beside the family (default: those of the family's learners it runs)"
          type: array
          uniqueItems: true
          items: {$ref: "#/$defs/algo"}
        metrics:
          description: "the metrics of the family's figure against episodes"
          type: array
          minItems: 1
          uniqueItems: true
          items: {$ref: "#/$defs/metric"}
          default: [pct_learned, value_error, acc_semi]
        compute_metric:
          description: "the metric of the family's figure against compute"
          $ref: "#/$defs/metric"
          default: value_error
        variants:
          type: object
          minProperties: 1
          additionalProperties:
            type: object
