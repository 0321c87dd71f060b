# ikbench: the paper reproduction (Caballero-Mora et al., Appl. Syst. Innov. 2026, 9(7), 140).
# Every key is described, typed and defaulted in src/ikbench/data/config.schema.yaml.
# Lengths in metres, angles in radians unless a key ends in _deg.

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

# Named robots (either form of `robot`), for the league and for any study that names one. The UR
# arms from Universal Robots' published DH parameters (UR3 with the paper's limits; UR5 and UR10
# with the manufacturer's +-2 pi); the others are the URDF/xacro files of the Robotics Toolbox's
# data package (`pip install 'ikbench[robots]'`, rtb-data; nothing is downloaded at run time).
robots:
  UR3:
    dh:
      a:     [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0]
      alpha: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
      d:     [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819]
    home_deg: [0.0, -90.0, -90.0, -90.0, 90.0, 0.0]
  UR5:
    dh:
      a:     [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0]
      alpha: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
      d:     [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
    joint_limits:
      lower: [-6.283185307179586, -6.283185307179586, -6.283185307179586, -6.283185307179586, -6.283185307179586, -6.283185307179586]
      upper: [6.283185307179586, 6.283185307179586, 6.283185307179586, 6.283185307179586, 6.283185307179586, 6.283185307179586]
    home_deg: [0.0, -90.0, -90.0, -90.0, 90.0, 0.0]
  UR10:
    dh:
      a:     [0.0, -0.612, -0.5723, 0.0, 0.0, 0.0]
      alpha: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
      d:     [0.1273, 0.0, 0.0, 0.163941, 0.1157, 0.0922]
    joint_limits:
      lower: [-6.283185307179586, -6.283185307179586, -6.283185307179586, -6.283185307179586, -6.283185307179586, -6.283185307179586]
      upper: [6.283185307179586, 6.283185307179586, 6.283185307179586, 6.283185307179586, 6.283185307179586, 6.283185307179586]
    home_deg: [0.0, -90.0, -90.0, -90.0, 90.0, 0.0]
  iiwa14:  # KUKA LBR iiwa 14 R820, 7 joints
    urdf: rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf
    base_link: base_link
    tip_link: tool0
  panda:  # Franka Emika Panda, 7 joints (xacro)
    urdf: rtbdata:xacro/qut_frankie_description/robots/panda_arm.urdf.xacro
    base_link: panda_link0
    tip_link: panda_link8
  irb140:  # ABB IRB 140
    urdf: rtbdata:xacro/abb_irb140_description/urdf/irb140.urdf
    base_link: base_link
    tip_link: tool0
  kr16:  # KUKA KR 16-2
    urdf: rtbdata:xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf
    base_link: base_link
    tip_link: tool0
  kr120:  # KUKA KR 120 R2500 pro
    urdf: rtbdata:xacro/kuka_description/kuka_kr120/urdf/kr120r2500pro.urdf
    base_link: base_link
    tip_link: tool0
  kr210:  # KUKA KR 210 L150
    urdf: rtbdata:xacro/kuka_description/kuka_kr210/urdf/kr210l150.urdf
    base_link: base_link
    tip_link: tool0
  puma560:  # Unimation Puma 560
    urdf: rtbdata:xacro/unimation_puma560_description/urdf/puma560_robot.urdf
    base_link: link1
    tip_link: link7
  # Arms the league was not developed on, from a second collection (example-robot-data, the
  # robots extra; its files lie under the distribution's cmeel.prefix/share folder).
  kinova:  # Kinova Jaco2 j2s6s200, 6 joints: joints 1, 4 and 6 continuous
    urdf: example-robot-data:cmeel.prefix/share/example-robot-data/robots/kinova_description/robots/kinova.urdf
    base_link: j2s6s200_link_base
    tip_link: j2s6s200_end_effector
  tiago:  # PAL TIAGo, a mobile manipulator: the prismatic torso lift, then its 7-joint arm
    urdf: example-robot-data:cmeel.prefix/share/example-robot-data/robots/tiago_description/robots/tiago.urdf
    base_link: base_footprint
    tip_link: arm_tool_link
  so100:  # SO-ARM100, 5 joints (the gripper joint left out)
    urdf: example-robot-data:cmeel.prefix/share/example-robot-data/robots/so_arm_description/urdf/so100.urdf
    base_link: base
    tip_link: gripper
  baxter_left:  # Rethink Baxter, a dual-arm tree: its left arm, 7 joints
    urdf: example-robot-data:cmeel.prefix/share/example-robot-data/robots/baxter_description/urdf/baxter.urdf
    base_link: torso
    tip_link: left_gripper
  z1:  # Unitree Z1, 6 joints, no spherical wrist (offsets between joints 4, 5 and 6)
    urdf: example-robot-data:cmeel.prefix/share/example-robot-data/robots/z1_description/urdf/z1.urdf
    base_link: link00
    tip_link: link06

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
  runs: 20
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
  timing_repeats: 25

# Table 3 and every choice the paper leaves open: each solver declares its hyperparameters with
# their defaults, the paper's values (`ikbench solvers PSO` lists them, with their meanings and
# ranges; src/ikbench/solvers/ holds the declarations and docs/solvers.md the protocol). A key
# set under solvers.<name>.hyperparameters here replaces the default. The Monte Carlo uses them
# when protocol.hyperparameters is "paper"; `tuning` is the box [lo, hi] the wrapper PSO
# searches for each numeric key (the other keys stay at their configured values). A hybrid
# "X+LM" runs X with X's hyperparameters, then polishes with LM; its own section (none here: the
# declared defaults) holds the polish settings.
solvers:
  PSO:
    tuning: {w_max: [0.6, 1.0], w_min: [0.1, 0.6], c1: [0.5, 2.5], c2: [0.5, 2.5]}
  GWO:
    tuning: {a_initial: [1.0, 3.0]}
  GA:
    tuning: {pc: [0.5, 1.0], pm: [0.01, 0.3]}
  JADE:
    tuning: {mu_F0: [0.1, 1.0], mu_CR0: [0.0, 1.0], p: [0.05, 0.3]}
  ALO:
    tuning: {elite_ratio: [0.0, 0.5]}

# Sections 4.2 and 5: the paper's Monte Carlo protocol (the study "paper", written under
# results/). Every study in `studies` starts from these values.
protocol:
  master_seed: 20260140
  poses: [home, industrial_painting, near_singular]
  solvers: [PSO, GWO, GA, JADE, ALO]
  population: 30
  max_iterations: 500
  stagnation: 300
  runs: 1000
  # One Snakemake job computes runs [k * runs_per_shard, (k + 1) * runs_per_shard) of
  # poses_per_shard poses for one solver; runs must be a multiple of runs_per_shard. Shard sizes
  # never change a number (seeds depend on master seed, pose and run index only). A job's fixed
  # cost (interpreter, imports, cached kernels, tables: ~1.3 s of CPU, docs/costs.md) is 30-40 %
  # of a 500-run job of the faster solvers; one job per solver (3 x 1000 runs, 20-60 s) makes it
  # a few per cent.
  runs_per_shard: 1000
  poses_per_shard: 3
  # paper: the Monte Carlo uses solvers.<name>.hyperparameters; tuned: the wrapper-PSO result
  # results/tuning/<name>.yaml (the Monte Carlo then waits for the tuning).
  hyperparameters: paper
  # A job logs a progress line every this many runs.
  progress_every: 50

# The paper's "wrapper PSO" (Table 3): our PSO searches each solver's box (solvers.<name>.tuning)
# to minimise its mean f_pose over validation poses that are not the test poses, with common
# random numbers across candidates. Results: results/tuning/<solver>.yaml and .trace.csv.
tuning:
  solvers: [PSO, GWO, GA, JADE, ALO]
  particles: 8
  iterations: 6
  # Validation poses: random reachable poses drawn from the master seed (names val0, val1, ...).
  validation:
    count: 3
    ill_conditioned_fraction: 0.0
    sigma_threshold: 0.01
  runs_per_pose: 4
  # Budget of each inner run (defaults: the protocol's).
  population: 30
  max_iterations: 500
  stagnation: 300

# Section 5: statistical tests and the success criterion of the summaries.
statistics:
  alpha: 0.05
  zero_method: wilcox
  success_position_mm: 1.0
  success_rotation_deg: 1.0

report:
  title: "UR3 inverse kinematics by metaheuristics: a reproduction"

# Studies beyond the paper, run by `snakemake -c2 studies`, each written under
# results/<name>/ with the same layout as the paper's results/. A study changes any of: poses (names of
# configured poses, or `generate` a workspace set), solvers, objective, runs, budget,
# hyperparameters; everything else comes from `protocol` and `objective`. `group` puts studies
# into one report section. Adding a study is a config edit.
studies:
  # Penalty ablation: the paper's poses, every solver and JADE+LM, 100 runs per variant.
  penalty_none:
    group: penalty_ablation
    title: "No singularity penalty"
    objective: {penalty: none}
    solvers: &ablation_solvers [PSO, GWO, GA, JADE, ALO, JADE+LM]
    runs: 100
    runs_per_shard: 100
  penalty_barrier:
    group: penalty_ablation
    title: "Barrier penalty (eq. 15, the paper's default)"
    objective: {penalty: barrier}
    solvers: *ablation_solvers
    runs: 100
    runs_per_shard: 100
  penalty_smooth:
    group: penalty_ablation
    title: "Smooth penalty as printed (eq. 16-17)"
    objective: {penalty: smooth}
    solvers: *ablation_solvers
    runs: 100
    runs_per_shard: 100
  residual_physical:
    group: penalty_ablation
    title: "Physical residual: ‖e_p‖² + (0.25 m × angle)², barrier penalty"
    objective: {penalty: barrier, residual: {kind: physical, length_scale: 0.25}}
    solvers: *ablation_solvers
    runs: 100
    runs_per_shard: 100
  # Workspace-wide: 100 poses drawn from the master seed, certified reachable by the analytic IK,
  # 20 % of them ill-conditioned (sigma_min of the best-conditioned exact solution < 0.01).
  workspace:
    group: workspace
    title: "Workspace-wide benchmark (100 random reachable poses)"
    poses:
      # sigma_floor 1e-3 = 10 x objective.eps: every pose has an exact solution outside the
      # barrier's penalised region (the search can reach it under the study's own objective).
      generate: {count: 100, ill_conditioned_fraction: 0.2, sigma_threshold: 0.01, sigma_floor: 0.001, prefix: ws}
    solvers: *ablation_solvers
    runs: 20
    runs_per_shard: 20
    poses_per_shard: 10
    # Every pose also solved once by batch IK (ikbench.solve_batch), to TRAC-IK's 1e-5 per axis.
    batch_ik: {epsilon: 1.0e-5, max_attempts: 100}

# The IK-solver league, run by `snakemake -c2 league` -> report/league.html: every
# solver below on TRAC-IK's protocol (random reachable configurations uniform within the joint
# limits, target FK(q), start = the nominal configuration midway between the limits, success =
# per-axis position and orientation error <= epsilon, a wall-time limit per query), plus the
# paper's poses and the workspace study's pose set. Queries and seeds come from the master seed
# and are the same for every solver (paired); success rates and times depend on the machine.
league:
  title: "IK-solver league: ikbench's solvers against TRAC-IK, least squares and the closed form"
  # Every robot of the registry above whose file is at hand (null; or a list of its names).
  robots: null
  time_limit_s: 0.005
  epsilon: 1.0e-5
  start: nominal
  poses: [home, industrial_painting, near_singular]
  workspace_study: workspace
  pose_runs: 2
  random_queries: 10000
  # One job per robot and solver: the largest list (the UR3's 10,000 random queries + its 206
  # paper and workspace queries) fits in one shard, so no job pays the ~5 s start-up twice.
  queries_per_shard: 10500
  # Timed with the machine to themselves: TRAC-IK (two threads per query), LSQ-LM-jit and the
  # toolbox's LM (the goal's solver and, on most arms, the fastest peer).
  exclusive_solvers: [TRAC-IK, LSQ-LM-jit, RTB-LM]
  # Per solver: `queries` random queries (default random_queries) and hyperparameter overrides.
  # The 5 ms-bound metaheuristics and hybrids get 500 random queries (they are context, not the
  # goal's comparison) so that the ten robots' league stays within ~15 min on 2 cores; the
  # paired tests use the queries common to the solvers.
  solvers:
    TRAC-IK: {}
    LSQ-LM-jit: {}
    LSQ-LM: {}
    LM-restarts: {}
    LM: {}
    Analytic: {}
    ikpy: {queries: 200}  # ~100 ms per query: a subset
    # The Robotics Toolbox's compiled solvers and Pinocchio's documented CLIK (docs/league.md);
    # GN, NR and the CLIK take ~1-3 ms per query, far from the fastest: a subset.
    RTB-LM: {}
    RTB-GN: {queries: 2000}
    RTB-NR: {queries: 2000}
    Pinocchio-CLIK: {queries: 2000}
    PSO: {queries: 500}
    GWO: {queries: 500}
    GA: {queries: 500}
    JADE: {queries: 500}
    ALO: {queries: 500}
    PSO+LM: {queries: 500}
    GWO+LM: {queries: 500}
    GA+LM: {queries: 500}
    JADE+LM: {queries: 500}
    ALO+LM: {queries: 500}

# Why our numbers differ from the paper's (report section "Why the numbers differ"): budgets cut
# on the curves above, fitted on the means and judged on held-out statistics, and hypotheses about
# how the paper's runs differed from its text. Each hypothesis is a variant of the protocol run as
# the study discrepancy/<name> (results/discrepancy/<name>/, `runs` runs per solver and pose,
# paired with the paper study's runs 0 .. runs-1) and scored beside the protocol on those runs.
# One that changes nothing but the stop rule is replayed from the paper study's curves instead
# (the same runs, bit for bit; docs/discrepancy.md).
discrepancy:
  runs: 200
  runs_per_shard: 200
  poses_per_shard: 3
  best_of: 1000           # the paper's best is a minimum of 1000 runs
  replicates: 200         # bootstrap replicates behind every interval (budgets refitted in each)
  # Known-truth calibration: the protocol run again under another seed (1000 runs per cell,
  # the paper's n), summarised as the paper prints its tables at planted budgets and under
  # wrong mechanisms; every decision of the section is run on those tables (docs/discrepancy.md).
  calibration:
    runs: 1000
    runs_per_shard: 1000    # one job per solver, as the paper study (a job's start-up is paid once)
    poses_per_shard: 3
    tables: 5               # known-truth tables per family / wrong mechanism
    budgets: [150, 4500]    # planted budgets (evaluations), log-uniform
  hypotheses:
    # The stagnation window swept in evaluations (100 .. 3000, about 3 .. 100 iterations at
    # m = 30 candidates per iteration; the protocol's 300 iterations are about 9000) and in
    # iterations (15, 30, 60 and the protocol's 300), so that "not supported" can be said of a
    # range. A window of S evaluations is ceil(S / m) iterations: 10 and 100 iterations would
    # rerun the 300- and 3000-evaluation windows bit for bit for PSO, GWO, JADE and ALO (m = 30;
    # GA has m = 28), so the iteration sweep takes settings between theirs (150 iterations was
    # tried: -0.003 [-0.004, -0.002], the protocol's score for twice the CPU of a short window).
    stagnation_evaluations_100:
      title: "Stagnation window of 100 evaluations"
      where: "Section 4.2: T_no-improv = 300 'consecutive iterations without improvement'"
      sweep: stagnation window in evaluations
      stagnation: 100
      stagnation_unit: evaluations
    stagnation_evaluations:
      title: "Stagnation window of 300 evaluations (10 iterations at N = 30)"
      where: "Section 4.2: T_no-improv = 300 'consecutive iterations without improvement'"
      sweep: stagnation window in evaluations
      stagnation_unit: evaluations
    stagnation_evaluations_1000:
      title: "Stagnation window of 1000 evaluations"
      where: "Section 4.2: T_no-improv = 300"
      sweep: stagnation window in evaluations
      stagnation: 1000
      stagnation_unit: evaluations
    stagnation_evaluations_3000:
      title: "Stagnation window of 3000 evaluations"
      where: "Section 4.2: T_no-improv = 300"
      sweep: stagnation window in evaluations
      stagnation: 3000
      stagnation_unit: evaluations
    stagnation_15:
      title: "Stagnation window of 15 iterations"
      where: "Section 4.2: T_no-improv = 300"
      sweep: stagnation window in iterations
      stagnation: 15
    stagnation_30:
      title: "Stagnation window of 30 iterations"
      where: "Section 4.2: T_no-improv = 300"
      sweep: stagnation window in iterations
      stagnation: 30
    stagnation_60:
      title: "Stagnation window of 60 iterations"
      where: "Section 4.2: T_no-improv = 300"
      sweep: stagnation window in iterations
      stagnation: 60
    # A relative tolerance whose window is counted in iterations (300) or evaluations (300, so
    # that it can act early).
    relative_tolerance:
      title: "Improvement counted only above 1 % of the best (relative tolerance 0.01)"
      where: "Sections 4.2 and 5.1: 'the solution failed to improve within the predefined stagnation window'"
      sweep: relative tolerance window
      tolerance: 0.01
    relative_tolerance_evaluations:
      title: "Relative tolerance 0.01 over a window of 300 evaluations"
      where: "Sections 4.2 and 5.1"
      sweep: relative tolerance window
      tolerance: 0.01
      stagnation_unit: evaluations
    smooth_rescaled:
      title: "Smooth penalty of eq. 16–17 with η = 10⁻³ (10⁻⁶ × the printed 1000)"
      where: "Abstract and Section 3.8: 'a smooth Jacobian-conditioning penalty'; eq. 16-17"
      objective: {penalty: smooth, eta: 1.0e-3}
    root_fitness:
      title: "Fitness = f_pose (the root of eq. 18, as Tables 8/10/12 report) instead of its square"
      where: "Eq. 18 prints the squared norm; Tables 8, 10, 12 tabulate its root"
      objective: {residual: {form: root}}
      # The other four select by rank (PSO, GWO, GA tournaments, JADE greedy), which a monotone
      # change of the fitness leaves unchanged bit for bit: only ALO's roulette sees it.
      solvers: [ALO]
    ga_matlab:
      title: "GA with MATLAB ga's default operators (crossover fraction = the paper's pc 0.85)"
      where: "Section 4.2 (MATLAB R2024b); Table 3: GA pc = 0.85, pm = 0.05; the paper's GA std is a third of ours"
      solvers: [GA]
      hyperparameters: {GA: {scheme: matlab}}
    wrap_bounds:
      title: "Joint bounds by wrapping (periodic) instead of clipping"
      where: "Eq. 20 and Tables 9, 11, 13: PSO's and GWO's best joints sit exactly at ±180°"
      solvers: [PSO, GA]
      hyperparameters: {PSO: {boundary: wrap}, GA: {boundary: wrap}}
    physical_residual:
      title: "Physically scaled residual: ‖e_p‖² + (0.25 m × angle)²"
      where: "Abstract: 'a physically scaled residual combining Cartesian position and orientation errors'"
      objective: {residual: {kind: physical, length_scale: 0.25}}
    # A combination chosen by hand after an earlier full run's singles had been seen (the
    # rule of discrepancy/combination.py applied to that run's paired differences
    # under the earlier mean + std score): relative tolerance over 300 evaluations (stop rule)
    # and the smooth penalty (objective.penalty / eta). It was not declared before its runs;
    # the report says so and checks it against the rule on the current run's singles.
    combined_best:
      title: "Combined: relative tolerance over 300 evaluations + smooth penalty"
      where: "Issue 17, item 5: combinations of the best single mechanisms"
      combines: [relative_tolerance_evaluations, smooth_rescaled]
