$schema: "https://json-schema.org/draft/2020-12/schema"
title: ikbench configuration
description: >
  The whole protocol of an ikbench study: robot, poses, trajectory, objective, LM baseline,
  solvers (hyperparameters and tuning boxes), Monte Carlo protocol, tuning, statistics, report
  and extra studies. Validated at workflow start, before the DAG is built, by `ikbench solve`
  and by ikbench.config.load_config, which fill the defaults below as snakemake.utils.validate
  does (the only place a default is written); ikbench.pipeline.checks then makes the checks a
  schema cannot. Every object rejects unknown keys, so a misspelt key stops the workflow with a
  message naming it. Lengths in m, angles in rad unless a key ends in _deg.
type: object
additionalProperties: false
required: [robot, poses]

$defs:
  robot:
    description: >
      The arm: a standard DH table (A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)) under dh, or the
      chain of a URDF (or xacro) file from base_link to tip_link (fixed joints folded in;
      revolute, continuous and prismatic joints; limits from the file). Both are the same chain
      model (ikbench.kinematics.chain).
    type: object
    additionalProperties: false
    if: {required: [urdf]}
    then:
      required: [urdf, base_link, tip_link]
      not: {required: [dh], description: "Give dh or urdf, not both."}
    else: {required: [dh]}
    properties:
      name: {type: string, default: robot, description: "Label used in reports."}
      dh:
        description: DH table, one entry per joint.
        type: object
        additionalProperties: false
        required: [a, alpha, d]
        properties:
          a: {type: array, items: {type: number}, minItems: 1, description: "Link lengths a_i, m."}
          alpha: {type: array, items: {type: number}, minItems: 1, description: "Link twists alpha_i, rad."}
          d: {type: array, items: {type: number}, minItems: 1, description: "Link offsets d_i, m."}
      urdf:
        description: "A URDF or .xacro file: a path, MODULE:relative/path inside an installed module (rtbdata:... needs the robots extra) or DISTRIBUTION:relative/path where an installed distribution put it (example-robot-data:cmeel.prefix/share/..., the robots extra)."
        type: string
        minLength: 1
      base_link: {type: string, minLength: 1, description: "The URDF link the chain starts at (the base frame)."}
      tip_link: {type: string, minLength: 1, description: "The URDF link the chain ends at (the tool frame whose pose is solved for)."}
      continuous_limits:
        description: "Range of every continuous (unbounded) URDF joint, rad."
        type: array
        items: {type: number}
        minItems: 2
        maxItems: 2
      joint_limits:
        description: Joint limits, rad (m for a prismatic joint; DH default [-pi, pi] on every joint; URDF default the file's).
        type: object
        additionalProperties: false
        properties:
          lower: {type: array, items: {type: number}, description: "Lower limits, rad (m for a prismatic joint)."}
          upper: {type: array, items: {type: number}, description: "Upper limits, rad (m for a prismatic joint)."}
      home_deg:
        description: "A well-conditioned configuration (deg, chain order, inside the joint limits); seeds LM and starts the trajectory task. Default all zeros (clipped into a URDF chain's limits). A chain with a prismatic joint takes home instead (a prismatic joint has no degrees)."
        type: array
        items: {type: number}
      home:
        description: "The same configuration in each joint's own unit (rad for a revolute joint, m for a prismatic one; chain order, inside the joint limits). Give home or home_deg, not both."
        type: array
        items: {type: number}

  vector3:
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  matrix3:
    type: array
    items: {$ref: "#/$defs/vector3"}
    minItems: 3
    maxItems: 3
  name:
    description: A name used in file paths (letters, digits, underscore).
    type: string
    pattern: "^[A-Za-z][A-Za-z0-9_]*$"
  solver_name:
    description: A registered solver (PSO, GWO, GA, JADE, ALO, LM) or a hybrid "X+LM".
    type: string
    pattern: "^[A-Za-z][A-Za-z0-9_]*(\\+LM)?$"
  pose:
    description: A target pose, position (m) plus a rotation matrix (row by row) or a rotation vector (rad).
    type: object
    additionalProperties: false
    required: [position]
    properties:
      position: {$ref: "#/$defs/vector3", description: "Flange position in the base frame, m."}
      rotation: {$ref: "#/$defs/matrix3", description: "Rotation matrix, row by row (orthonormal, det +1 within 1e-6)."}
      rotvec: {$ref: "#/$defs/vector3", description: "Rotation vector (axis * angle, rad), UR's p[rx, ry, rz]."}
    oneOf:
      - required: [rotation]
      - required: [rotvec]
  box:
    description: "Tuning box of one numeric hyperparameter: [lo, hi] with lo <= hi."
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  tuning_box:
    description: Hyperparameter -> [lo, hi] searched by the wrapper PSO (empty = nothing to tune).
    type: object
    additionalProperties: {$ref: "#/$defs/box"}
    default: {}
  boundary:
    description: "Boundary handling: clip (projection), wrap (periodic) or redraw (uniform in the box)."
    type: string
    enum: [clip, wrap, redraw]
  budget_population:
    description: Population size N of every metaheuristic.
    type: integer
    minimum: 4
  budget_iterations:
    description: Iteration limit T_max (update steps after the initial population).
    type: integer
    minimum: 0
  budget_stagnation:
    description: Stop after this many consecutive iterations without strict improvement of the best (null = never).
    type: [integer, "null"]
    minimum: 1
  hyperparameter_source:
    description: "paper: the Monte Carlo uses solvers.<name>.hyperparameters; tuned: the wrapper-PSO result results/tuning/<name>.yaml (tuned once, with the top-level objective; a hybrid X+LM uses X's)."
    type: string
    enum: [paper, tuned]
  penalty_kind:
    description: "none | barrier (eq. 15: + eta if sigma_min < eps) | smooth (eq. 16-17: + eta / (sigma_min + eps))."
    type: string
    enum: [none, barrier, smooth]
  residual_kind:
    description: "matrix: ||e_p||^2 + ||R_d - R||_F^2 (the paper); physical: ||e_p||^2 + (length_scale * angle)^2."
    type: string
    enum: [matrix, physical]
  positive:
    type: number
    exclusiveMinimum: 0
  generated_poses:
    description: >
      A pose set drawn from the master seed (and the study name): count poses, each certified
      reachable by the analytic IK; a share ill_conditioned_fraction of them (spread evenly over
      the names) has sigma_min of its best-conditioned exact solution below sigma_threshold, the
      rest above it. Names are <prefix>000, <prefix>001, ... (known from the config alone).
    type: object
    additionalProperties: false
    required: [count]
    properties:
      count: {type: integer, minimum: 1, maximum: 100000, description: "Number of poses."}
      ill_conditioned_fraction:
        type: number
        minimum: 0
        maximum: 1
        default: 0.0
        description: Share of ill-conditioned poses (floor(count * fraction) of them).
      sigma_threshold:
        type: number
        exclusiveMinimum: 0
        default: 0.01
        description: sigma_min (m/rad) of the best exact solution below which a pose is ill-conditioned.
      sigma_floor:
        type: number
        minimum: 0
        default: 0.0
        description: >
          Poses whose best exact solution has sigma_min (m/rad) below this are redrawn. Keep it
          above objective.eps so that every pose is reachable outside the barrier's penalised
          region (a pose reachable only there is unreachable for the penalised search).
      prefix:
        $ref: "#/$defs/name"
        default: ws
        description: Name prefix of the generated poses.
  objective_override:
    description: Objective settings of a study; a missing key takes the top-level objective's value.
    type: object
    additionalProperties: false
    properties:
      penalty: {$ref: "#/$defs/penalty_kind"}
      eta: {$ref: "#/$defs/positive", description: "Penalty weight eta (fitness units)."}
      eps: {$ref: "#/$defs/positive", description: "Penalty threshold / offset eps on sigma_min (m/rad)."}
      residual:
        description: Residual kind and scale (a missing key takes the top-level value).
        type: object
        additionalProperties: false
        properties:
          kind: {$ref: "#/$defs/residual_kind"}
          length_scale: {$ref: "#/$defs/positive", description: "m/rad, weighs the geodesic angle (physical only)."}
          form: {$ref: "#/$defs/residual_form"}
  residual_form:
    description: "squared: the residual itself (eq. 18 as printed); root: its square root, i.e. f_pose (matrix kind only), plus the penalty."
    type: string
    enum: [squared, root]
  hypothesis:
    description: >
      One hypothesis of the discrepancy stage: a variant of the protocol run as the study
      discrepancy/<name> under results/discrepancy/<name>/ (runs, shard size and pose block from
      the discrepancy section). Keys not given take the protocol's or the top-level objective's
      value; an entry that changes no run is an error.
    type: object
    additionalProperties: false
    properties:
      title: {type: string, description: "Row label of the hypothesis in the report. Default: its name."}
      where: {type: string, description: "Where in the paper the hypothesis comes from (section, equation, table)."}
      sweep: {type: string, description: "Name of a sweep the hypothesis is one setting of (the protocol is another): when no setting of a sweep is supported, the report rejects the mechanism over the swept range instead of saying 'not supported at this setting'."}
      combines:
        description: "Single hypotheses (by name) this one combines: their run keys merged (no other run key beside it; two of them setting one key differently is an error). The report checks the choice against the stated rule (discrepancy.combination) on the singles' held-out results."
        type: array
        items: {$ref: "#/$defs/name"}
        minItems: 2
        uniqueItems: true
      objective: {$ref: "#/$defs/objective_override"}
      solvers:
        description: Solvers it runs (default protocol.solvers); the paper study's runs stand in for the others.
        type: array
        items: {$ref: "#/$defs/solver_name"}
        minItems: 1
        uniqueItems: true
      population: {$ref: "#/$defs/budget_population"}
      max_iterations: {$ref: "#/$defs/budget_iterations"}
      stagnation: {$ref: "#/$defs/budget_stagnation"}
      stagnation_unit:
        description: "Unit of the stagnation window: iterations (the protocol) or evaluations (window = ceil(S / candidates per iteration) iterations)."
        type: string
        enum: [iterations, evaluations]
      tolerance:
        description: "Relative stop tolerance tau >= 0: also stop when the best fitness improved by at most tau times its value over the last stagnation window (0 = the strict rule)."
        type: number
        minimum: 0
      hyperparameters:
        description: "Per-solver overrides of solvers.<name>.hyperparameters, e.g. {PSO: {boundary: wrap}}."
        type: object
        propertyNames: {$ref: "#/$defs/solver_name"}
        additionalProperties: {type: object}
  study:
    description: >
      One study beside the paper reproduction, written under results/<name>/. Keys not given
      take the value of the protocol section (poses, solvers, runs, runs_per_shard,
      poses_per_shard, population, max_iterations, stagnation, hyperparameters) or of the
      top-level objective.
    type: object
    additionalProperties: false
    properties:
      group: {$ref: "#/$defs/name", description: "Report section the study belongs to (studies of one group are compared). Default: the study name."}
      title: {type: string, description: "Heading of the study in the report. Default: the study name."}
      description: {type: string, default: "", description: "A sentence or two for the report."}
      poses:
        description: "Names of configured poses, or {generate: {...}} for a workspace set. Default protocol.poses."
        oneOf:
          - type: array
            items: {$ref: "#/$defs/name"}
            minItems: 1
            uniqueItems: true
          - type: object
            additionalProperties: false
            required: [generate]
            properties:
              generate: {$ref: "#/$defs/generated_poses"}
      solvers:
        description: Solvers of the study (hybrids X+LM allowed). Default protocol.solvers.
        type: array
        items: {$ref: "#/$defs/solver_name"}
        minItems: 1
        uniqueItems: true
      objective: {$ref: "#/$defs/objective_override"}
      runs: {type: integer, minimum: 1, description: "Runs per solver and pose. Default protocol.runs."}
      runs_per_shard: {type: integer, minimum: 1, description: "Runs per job. Default protocol.runs_per_shard."}
      poses_per_shard: {type: integer, minimum: 1, description: "Poses per job. Default protocol.poses_per_shard."}
      population: {$ref: "#/$defs/budget_population"}
      max_iterations: {$ref: "#/$defs/budget_iterations"}
      stagnation: {$ref: "#/$defs/budget_stagnation"}
      hyperparameters: {$ref: "#/$defs/hyperparameter_source"}
      batch_ik:
        description: >
          Also solve every pose of the study once with batch IK (ikbench.solve_batch: LSQ-LM
          with restarts, all poses in one compiled call on the job's cores, attempt 0 from the
          nominal start) -> results/<name>/batch_ik.parquet and a row in the report. Absent: no
          batch IK.
        type: object
        additionalProperties: false
        properties:
          epsilon: {type: number, exclusiveMinimum: 0, default: 1.0e-5, description: "Success: both per-axis errors <= epsilon (m and rad)."}
          max_attempts: {type: integer, minimum: 1, default: 100, description: "LM attempts per pose (1 = no restarts)."}

properties:
  robot: {$ref: "#/$defs/robot"}
  robots:
    description: "Named robots (either form of robot), e.g. for the league; the key is the robot's name."
    type: object
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/robot"}
    default: {}

  poses:
    description: Named target poses (the paper's Table 4). protocol.poses picks the test poses.
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/pose"}

  trajectory:
    description: The sequential trajectory task (Table 18).
    type: object
    additionalProperties: false
    default: {}
    properties:
      waypoints:
        description: Ordered waypoints, each a pose with a name.
        type: array
        default: []
        items:
          type: object
          additionalProperties: false
          required: [name, position]
          properties:
            name: {$ref: "#/$defs/name"}
            position: {$ref: "#/$defs/vector3", description: "m."}
            rotation: {$ref: "#/$defs/matrix3", description: "Rotation matrix, row by row."}
            rotvec: {$ref: "#/$defs/vector3", description: "Rotation vector, rad."}
          oneOf:
            - required: [rotation]
            - required: [rotvec]
      rotation_tolerance:
        type: number
        exclusiveMinimum: 0
        default: 1.0e-3
        description: Max |R^T R - I| of a printed rotation matrix that is projected onto SO(3) instead of rejected.
      runs: {type: integer, minimum: 1, default: 20, description: "Repetitions of the whole task per solver."}
      solvers:
        description: Solvers that run the task (LM included as the baseline).
        type: array
        items: {$ref: "#/$defs/solver_name"}
        uniqueItems: true
        default: [PSO, GWO, GA, JADE, ALO, LM]

  objective:
    description: The search fitness (Sections 3.7-3.8); the reported objective is always f_pose.
    type: object
    additionalProperties: false
    default: {}
    properties:
      penalty: {$ref: "#/$defs/penalty_kind", default: barrier}
      eta: {$ref: "#/$defs/positive", default: 1000.0, description: "Penalty weight eta (fitness units)."}
      eps: {$ref: "#/$defs/positive", default: 1.0e-4, description: "Penalty threshold / offset eps on sigma_min (m/rad)."}
      residual:
        description: The pose residual of the search fitness.
        type: object
        additionalProperties: false
        default: {}
        properties:
          kind: {$ref: "#/$defs/residual_kind", default: matrix}
          length_scale: {$ref: "#/$defs/positive", default: 0.25, description: "m/rad, weighs the geodesic angle (physical only)."}
          form: {$ref: "#/$defs/residual_form", default: squared}

  lm:
    description: >
      The Levenberg-Marquardt baseline (Sections 4.1 and 6). Its settings (mu0, mu_decrease,
      mu_increase, tolerance, max_iterations, singular_penalty, singular_eps) are declared once,
      by LM (ikbench.solvers.levenberg_marquardt.LM_HYPERPARAMETERS), and written here with
      their bounds and defaults when a config is validated for the workflow
      (ikbench.solvers.solver_schema), which then refuses any other key; `ikbench solvers LM`
      lists them.
    type: object
    default: {}
    properties:
      timing_repeats: {type: integer, minimum: 1, default: 25, description: "The LM time reported is the median of this many identical solves."}

  solvers:
    description: >
      Per solver: hyperparameters (a missing key takes the solver's declared default) and the
      wrapper-PSO tuning box. A hybrid "X+LM" uses X's hyperparameters plus its own (the LM
      polish). The sections of the metaheuristics (built-in, and the plugins a config names)
      and the hyperparameters of X+LM are written here from the solvers' own declarations
      when a config is validated (ikbench.solvers.solver_schema; `ikbench solvers NAME` lists
      them), so they are not repeated in this file.
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/solver_name"}
    properties: {}
    patternProperties:
      "\\+LM$":
        description: "A hybrid X+LM: X's hyperparameters (from solvers.X) plus the LM polish settings here."
        type: object
        additionalProperties: false
        default: {}
        properties:
          hyperparameters:
            description: The LM polish settings (X's hyperparameters come from solvers.X); their properties are generated from the hybrid's declarations.
            type: object
            default: {}
    additionalProperties:
      description: Another registered metaheuristic (its keys are checked by the solver when a job starts).
      type: object
      additionalProperties: false
      properties:
        hyperparameters: {type: object, default: {}, description: "Hyperparameters of the solver."}
        tuning: {$ref: "#/$defs/tuning_box"}

  protocol:
    description: The paper's Monte Carlo protocol (Sections 4.2 and 5); the study "paper", written under results/.
    type: object
    additionalProperties: false
    default: {}
    properties:
      master_seed: {type: integer, minimum: 0, default: 20260140, description: "Every random stream derives from it (seeding.run_generator)."}
      poses:
        description: The test poses (names in `poses`).
        type: array
        items: {$ref: "#/$defs/name"}
        minItems: 1
        uniqueItems: true
        default: [home, industrial_painting, near_singular]
      solvers:
        description: The compared solvers.
        type: array
        items: {$ref: "#/$defs/solver_name"}
        minItems: 1
        uniqueItems: true
        default: [PSO, GWO, GA, JADE, ALO]
      population: {$ref: "#/$defs/budget_population", default: 30}
      max_iterations: {$ref: "#/$defs/budget_iterations", default: 500}
      stagnation: {$ref: "#/$defs/budget_stagnation", default: 300}
      runs: {type: integer, minimum: 1, default: 1000, description: "Monte Carlo runs per solver and pose."}
      runs_per_shard: {type: integer, minimum: 1, default: 250, description: "Runs per job; runs must be a multiple of it."}
      poses_per_shard: {type: integer, minimum: 1, default: 1, description: "Poses per job (consecutive poses of the set)."}
      hyperparameters: {$ref: "#/$defs/hyperparameter_source", default: paper}
      progress_every: {type: integer, minimum: 1, default: 50, description: "A Monte Carlo job logs a progress line every this many runs (not a param: changing it reruns nothing)."}

  tuning:
    description: The wrapper PSO that tunes each solver's hyperparameters (Table 3).
    type: object
    additionalProperties: false
    default: {}
    properties:
      solvers:
        description: Solvers to tune (each needs a non-empty solvers.<name>.tuning box to search anything).
        type: array
        items: {$ref: "#/$defs/solver_name"}
        uniqueItems: true
        default: [PSO, GWO, GA, JADE, ALO]
      particles: {type: integer, minimum: 4, default: 8, description: "Wrapper-PSO swarm size."}
      iterations: {type: integer, minimum: 0, default: 6, description: "Wrapper-PSO iterations."}
      validation:
        description: The validation poses, drawn like a generated pose set (names val0, val1, ...), never the test poses.
        type: object
        additionalProperties: false
        default: {}
        properties:
          count: {type: integer, minimum: 1, default: 3, description: "Number of validation poses."}
          ill_conditioned_fraction: {type: number, minimum: 0, maximum: 1, default: 0.0, description: "Share of ill-conditioned validation poses."}
          sigma_threshold: {type: number, exclusiveMinimum: 0, default: 0.01, description: "Ill-conditioning threshold on sigma_min (m/rad)."}
          sigma_floor: {type: number, minimum: 0, default: 0.0, description: "Redraw a validation pose whose best sigma_min is below this (m/rad); 0 keeps every draw."}
      runs_per_pose: {type: integer, minimum: 1, default: 4, description: "Inner runs per validation pose and candidate (common random numbers)."}
      population: {$ref: "#/$defs/budget_population", default: 30}
      max_iterations: {$ref: "#/$defs/budget_iterations", default: 500}
      stagnation: {$ref: "#/$defs/budget_stagnation", default: 300}

  statistics:
    description: Statistical tests (Section 5) and the success criterion of the summaries.
    type: object
    additionalProperties: false
    default: {}
    properties:
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05, description: "Significance level."}
      zero_method: {type: string, enum: [wilcox, pratt, zsplit], default: wilcox, description: "scipy.stats.wilcoxon zero_method."}
      success_position_mm: {type: number, exclusiveMinimum: 0, default: 1.0, description: "A run succeeds if its position error is below this (mm) ..."}
      success_rotation_deg: {type: number, exclusiveMinimum: 0, default: 1.0, description: "... and its rotation error below this (deg)."}

  report:
    description: Report options.
    type: object
    additionalProperties: false
    default: {}
    properties:
      title: {type: string, default: "UR3 inverse kinematics by metaheuristics: a reproduction", description: "Report title."}
      ecdf_targets:
        description: "Targets of the runtime-to-target ECDFs (figure S2 and the studies' pooled ECDFs), the same for every solver and pose: a run reaches a target when its f_pose falls to the f_pose of a pose off by position_mm (mm) and a rotation by rotation_deg (deg), sqrt((mm/1000)^2 + 8 sin^2(deg/2)) (ikbench.report.figures.ecdf_targets)."
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [position_mm, rotation_deg]
          properties:
            position_mm: {type: number, exclusiveMinimum: 0, description: "Position tolerance (mm)."}
            rotation_deg: {type: number, exclusiveMinimum: 0, description: "Rotation tolerance (deg)."}
        default:
          - {position_mm: 10.0, rotation_deg: 1.0}
          - {position_mm: 1.0, rotation_deg: 0.1}
          - {position_mm: 0.001, rotation_deg: 0.0001}

  league:
    description: "The IK-solver league (target `league`, report/league.html): every listed solver on TRAC-IK's protocol (random reachable configurations, target FK(q), start at the nominal configuration, per-axis success tolerance, a wall-time limit per query) plus configured poses and a study's generated pose set; queries and seeds from protocol.master_seed, the same for every solver. Times and success rates depend on the machine."
    type: object
    additionalProperties: false
    default: {}
    properties:
      title: {type: string, default: "IK-solver league", description: "Title of report/league.html."}
      time_limit_s: {type: number, exclusiveMinimum: 0, default: 0.005, description: "Wall-time limit of each query (s), for every solver (TRAC-IK's timeout)."}
      epsilon: {type: number, exclusiveMinimum: 0, default: 1.0e-5, description: "Success: position (m) and orientation (rad, rotation vector of R_d R^T) error within this on every Cartesian axis; also the stop tolerance of solvers with an epsilon hyperparameter."}
      robots:
        description: "Robots of the league (names in the top-level robots registry), each run by every solver on its own paired queries; null: every registry entry whose file is at hand (a URDF inside a module that is not installed, e.g. rtbdata without the robots extra, is left out); a config without a robots registry: its own robot. The configured poses and the workspace set are queries of the study robot (the entry named like robot.name) only."
        type: ["array", "null"]
        items: {type: string}
        uniqueItems: true
        minItems: 1
        default: null
      start:
        description: "Start configuration of every solver: nominal = midway between the joint limits (TRAC-IK's protocol), home = the robot's home (robot.home_deg or robot.home)."
        type: string
        enum: [nominal, home]
        default: nominal
      poses:
        description: Configured poses (names in `poses`) added as queries.
        type: array
        items: {type: string}
        uniqueItems: true
        default: []
      workspace_study:
        description: "A study with a generated pose set (studies.<name>.poses.generate) whose poses are added as queries; null for none."
        type: ["string", "null"]
        default: null
      pose_runs: {type: integer, minimum: 1, default: 1, description: "Runs (seeds) per configured and workspace pose."}
      random_queries: {type: integer, minimum: 0, default: 10000, description: "Random configurations solved by each solver unless its entry sets `queries`."}
      queries_per_shard: {type: integer, minimum: 1, default: 5000, description: "Queries of one job (a shard never changes a number; only the timing)."}
      exclusive_solvers:
        description: "Solvers whose shard jobs have the machine to themselves (threads = every core Snakemake is given: TRAC-IK runs two threads per query, and the goal's comparison is timed without a neighbour); every other solver's shard job claims one core, so on two cores two of them run side by side."
        type: array
        items: {type: string}
        uniqueItems: true
        default: [TRAC-IK, LSQ-LM-jit]
      throughput:
        description: "Throughput per robot in the same run (rule league_throughput; needs TRAC-IK among the solvers): TRAC-IK one call at a time and with one process per core, and ikbench.solve_batch on the same cores, on the robot's first `queries` random queries; null: not measured."
        type: ["object", "null"]
        additionalProperties: false
        default: {}
        properties:
          queries: {type: integer, minimum: 1, default: 2000, description: "Random queries of each measurement."}
          workers: {type: integer, minimum: 1, default: 2, description: "Processes (TRAC-IK) and numba threads (solve_batch) of the parallel rows: one per core."}
          max_attempts: {type: integer, minimum: 1, default: 100, description: "solve_batch's attempts per query (its restarts; it has no time limit)."}
      solvers:
        description: "Solver name (any registered solver, a hybrid X+LM or a peer: TRAC-IK, LSQ-LM, LSQ-LM-jit, LM-restarts, Analytic, ikpy, RTB-LM, RTB-GN, RTB-NR, Pinocchio-CLIK) -> its league settings. A solver whose optional package is not installed is left out of the league (the workflow prints the install command; docs/league.md)."
        type: object
        default: {}
        propertyNames: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_-]*(\\+LM)?$"}
        additionalProperties:
          type: ["object", "null"]
          additionalProperties: false
          properties:
            queries: {type: integer, minimum: 0, description: "Random queries of this solver (default random_queries); the first ones of the common random set."}
            hyperparameters: {type: object, default: {}, description: "Overrides of the solver's hyperparameters (metaheuristics and hybrids start from solvers.<name>, LM from the lm section)."}

  studies:
    description: Extra studies, run by the target `studies`. Names become directories under results/.
    type: object
    default: {}
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties: {$ref: "#/$defs/study"}

  discrepancy:
    description: >
      The discrepancy stage (section "Why the numbers differ" of the report; docs/discrepancy.md):
      cut-point families and the mean-matched protocol on the paper study's curves, fitted on
      the means and judged on held-out statistics (std, best, the means at a left-out pose,
      Tables 5, 6, 15, Wilcoxon), and hypotheses about how the paper's runs differed from its
      text, each run as a variant and scored beside the protocol on the same runs, paired;
      every decision calibrated on tables of known truth (calibration).
    type: object
    additionalProperties: false
    default: {}
    properties:
      runs: {type: integer, minimum: 2, default: 200, description: "Runs per solver and pose of every hypothesis (runs 0 .. runs-1, paired with the paper study's)."}
      runs_per_shard: {type: integer, minimum: 1, default: 200, description: "Runs per Monte Carlo job of a hypothesis (runs must be a multiple)."}
      poses_per_shard: {type: integer, minimum: 1, default: 3, description: "Poses per Monte Carlo job of a hypothesis."}
      best_of: {type: integer, minimum: 1, default: 1000, description: "The paper's runs per cell: its best is judged as the minimum of this many runs (a two-sided test, with a model of our lower tail below all our runs); its sampling error widens our intervals."}
      replicates: {type: integer, minimum: 2, default: 200, description: "Bootstrap replicates (runs resampled within each cell, budgets refitted in each) behind every interval of the stage."}
      calibration:
        description: >
          Known-truth calibration of the stage's decisions: held-aside runs of the protocol
          (another seed, the study discrepancy/_heldaside under results/discrepancy/_heldaside/)
          summarised as the paper prints its tables, at known budgets and under wrong
          mechanisms; every decision of the section is run on them and its true- and
          false-positive rates reported (docs/discrepancy.md).
        type: object
        additionalProperties: false
        default: {}
        properties:
          runs: {type: integer, minimum: 2, default: 1000, description: "Held-aside runs per solver and pose (the paper's n, best_of, so that every known-truth table is a paper-style table of as many runs)."}
          runs_per_shard: {type: integer, minimum: 1, default: 1000, description: "Held-aside runs per Monte Carlo job (runs must be a multiple)."}
          poses_per_shard: {type: integer, minimum: 1, default: 3, description: "Poses per Monte Carlo job of the held-aside runs."}
          tables: {type: integer, minimum: 1, default: 5, description: "Known-truth tables per budget family (each a planted budget or budget vector) and per wrong mechanism of a kind (another solver's runs, a rescaling)."}
          budgets:
            description: "Range [low, high] (evaluations) of the planted budgets, drawn log-uniform from the master seed."
            type: array
            items: {type: number, exclusiveMinimum: 0}
            minItems: 2
            maxItems: 2
            default: [150, 4500]
      hypotheses:
        description: Hypothesis name -> variant of the protocol (see $defs/hypothesis).
        type: object
        default: {}
        propertyNames: {$ref: "#/$defs/name"}
        additionalProperties: {$ref: "#/$defs/hypothesis"}
