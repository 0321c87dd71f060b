# config/test.yaml: the paper study made tiny, plus one tiny extra study, so that the whole DAG
# runs end to end in a few minutes (the workflow tests use it):
#   snakemake -c2 --configfile config/test.yaml            # the paper DAG, small
#   snakemake -c2 studies --configfile config/test.yaml    # the tiny study (target first:
#                                                          # --configfile takes every word after it)
# The file replaces config/config.yaml entirely (the Snakefile reads config/config.yaml only
# when no --configfile is given). Same robot, poses, waypoints, objective and LM settings;
# smaller budget (N 10, T_max 40), 8 runs in 2 shards per solver and pose, short tuning.

robot:
  # Standard DH: A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Paper Table 2 / Universal Robots.
  name: UR3
  dh:
    a:     [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0]
    alpha: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
    d:     [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819]
  # Eq. (20): every joint in [-pi, pi].
  joint_limits:
    lower: [-3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793, -3.141592653589793]
    upper: [3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793, 3.141592653589793]
  # A safe, well-conditioned home configuration: elbow bent (q3 = -90, away from the elbow
  # singularity q3 = 0), wrist not flat (q5 = 90, away from q5 = 0), wrist centre off the base
  # axis. sigma_min(J) = 0.123 here. It seeds the LM baseline and starts the trajectory task.
  home_deg: [0.0, -90.0, -90.0, -90.0, 90.0, 0.0]

# Table 4: the three test poses (position in m, rotation matrix row by row).
poses:
  home:
    position: [0.2954, -0.1104, 0.3131]
    rotation: [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]
  industrial_painting:
    position: [0.2954, -0.1104, 0.4789]
    rotation: [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
  near_singular:
    position: [0.2954, -0.1104, 0.6380]
    rotation: [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]

# Table 18: the sequential trajectory task. Waypoint 3's (3,2) entry is -0.9959 (the paper prints
# 1, which is not a rotation).
trajectory:
  waypoints:
    - name: initial_pose
      position: [0.2954, -0.1104, 0.3131]
      rotation: [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]
    - name: intermediate_1
      position: [0.1104, 0.2964, 0.3131]
      rotation: [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]
    - name: intermediate_2
      position: [-0.2130, 0.1928, 0.4789]
      rotation: [[0.9959, -0.0904, 0], [0, 0, 1], [-0.0904, -0.9959, 0]]
    - name: final_approach
      position: [-0.3838, -0.0408, 0.2462]
      rotation: [[-0.3857, 0.7348, -0.5578], [0.9226, 0.3072, -0.2332], [0, -0.6045, -0.7965]]
  # Rotation matrices above are printed to 4 decimals; they are projected onto SO(3) (nearest
  # rotation) when their error is below this tolerance, and rejected above it.
  rotation_tolerance: 1.0e-3
  runs: 2
  # Every solver runs the task; each waypoint is warm-started from the previous waypoint's
  # solution (the first from robot.home_deg), as the paper did. LM is the baseline.
  solvers: [PSO, GWO, GA, JADE, ALO, LM]

# Sections 3.7-3.8. The search fitness is ||e_p||^2 + ||e_R||^2 + penalty(sigma_min(J)).
objective:
  penalty: barrier        # none | barrier (eq. 15: + eta if sigma_min < eps) | smooth (eq. 16-17: + eta / (sigma_min + eps))
  eta: 1000.0
  eps: 1.0e-4
  # The pose residual of the search fitness: matrix = ||e_p||^2 + ||R_d - R||_F^2 (the paper);
  # physical = ||e_p||^2 + (length_scale * geodesic angle)^2 (length_scale in m/rad).
  residual:
    kind: matrix
    length_scale: 0.25

# Section 4.1 / 6: the Levenberg-Marquardt baseline.
lm:
  # Its settings (mu0, mu_decrease, mu_increase, tolerance, max_iterations, singular_penalty,
  # singular_eps) default to the paper's, declared once by LM: `ikbench solvers LM` lists them;
  # set one here to change it.
  # Seconds of LM timing are tiny (~0.1 ms): the reported time is the median of this many
  # identical solves (the first solve's result is the one reported).
  timing_repeats: 3

solvers:
  PSO:
    tuning: {w_max: [0.6, 1.0], c1: [0.5, 2.5]}
  GWO:
    tuning: {a_initial: [1.0, 3.0]}
  GA:
    tuning: {pc: [0.5, 1.0], pm: [0.01, 0.3]}
  JADE:
    tuning: {mu_F0: [0.1, 1.0], p: [0.05, 0.3]}
  ALO:
    tuning: {elite_ratio: [0.0, 0.5]}

protocol:
  master_seed: 20260140
  poses: [home, industrial_painting, near_singular]
  solvers: [PSO, GWO, GA, JADE, ALO]
  population: 10
  max_iterations: 40
  stagnation: 30
  runs: 8
  runs_per_shard: 4
  # the three poses in one job (block "home-near_singular"): fewer, longer jobs for the tests
  poses_per_shard: 3
  hyperparameters: paper
  progress_every: 2

tuning:
  solvers: [PSO, GWO, GA, JADE, ALO]
  particles: 4
  iterations: 1
  validation: {count: 2, ill_conditioned_fraction: 0.0, sigma_threshold: 0.01}
  runs_per_pose: 1
  population: 10
  max_iterations: 20
  stagnation: 20

statistics:
  alpha: 0.05
  zero_method: wilcox
  success_position_mm: 1.0
  success_rotation_deg: 1.0

report:
  title: "ikbench test run"

# One tiny extra study: a generated workspace set of 4 poses (1 ill-conditioned),
# two solvers including the hybrid, the smooth penalty, 2 runs, 2 poses per job, batch IK.
studies:
  tiny:
    group: tiny
    title: "Tiny workspace study"
    poses:
      generate: {count: 4, ill_conditioned_fraction: 0.25, sigma_threshold: 0.01, prefix: tw}
    solvers: [GWO, JADE+LM]
    objective: {penalty: smooth}
    runs: 2
    runs_per_shard: 2
    poses_per_shard: 2
    batch_ik: {max_attempts: 20}

# Two robots of the league: the study robot from its DH table and a 7-joint arm from its URDF.
robots:
  UR3:
    dh:
      a:     [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0]
      alpha: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
      d:     [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819]
    home_deg: [0.0, -90.0, -90.0, -90.0, 90.0, 0.0]
  iiwa14:  # KUKA LBR iiwa 14 R820, 7 joints
    urdf: rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf
    base_link: base_link
    tip_link: tool0

# The league made tiny (target `league`): two robots, 12 random queries for the peers, 4 for the
# others.
league:
  title: "Tiny IK-solver league"
  robots: [UR3, iiwa14]
  time_limit_s: 0.005
  epsilon: 1.0e-5
  start: nominal
  poses: [home]
  workspace_study: tiny
  pose_runs: 1
  random_queries: 12
  queries_per_shard: 10
  # no shard claims both cores: the tests time nothing, and two shards side by side keep the
  # second core busy (the league step of the tests' shared run: ~41 s -> ~33 s at -c2)
  exclusive_solvers: []
  solvers:
    TRAC-IK: {}
    LSQ-LM-jit: {}
    LM-restarts: {}
    Analytic: {}
    GWO: {queries: 4}
    JADE+LM: {queries: 4}

# The discrepancy stage made tiny: two hypotheses, 4 runs in one job per solver.
discrepancy:
  runs: 4
  runs_per_shard: 4
  poses_per_shard: 3
  best_of: 1000
  replicates: 50
  calibration:
    runs: 8
    runs_per_shard: 8
    poses_per_shard: 3
    tables: 2
    budgets: [20, 300]
  hypotheses:
    stagnation_evaluations:
      title: "Stagnation window of 30 evaluations"
      where: "Section 4.2"
      sweep: stagnation window in evaluations
      stagnation_unit: evaluations
    # a second setting of the sweep (PSO only, to stay small): the report's sweep sentence
    stagnation_evaluations_100:
      title: "Stagnation window of 100 evaluations"
      where: "Section 4.2"
      sweep: stagnation window in evaluations
      stagnation: 100
      stagnation_unit: evaluations
      solvers: [PSO]
    wrap_bounds:
      title: "Joint bounds by wrapping"
      where: "Eq. 20"
      solvers: [PSO]
      hyperparameters: {PSO: {boundary: wrap}}
