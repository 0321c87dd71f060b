# config/iiwa14.yaml: the paper's study, unchanged, on a 7-joint arm (the KUKA LBR iiwa 14 R820 from
# its URDF in rtb-data; `pip install 'ikbench[robots]'`), with config/test.yaml's small budgets so
# that the whole DAG runs in a few minutes:
#   snakemake -c2 --configfile config/iiwa14.yaml
# Every table and figure that has a meaning for this arm is produced; the rest say why not in the
# report (no closed-form IK, hence no analytic branches; the paper's numbers are the UR3's, so
# the tables show ours alone and the discrepancy stage, which explains them, is not run). The
# paper's poses and waypoints were chosen for the UR3, so this arm has its own: the forward
# kinematics of the joint vectors in the comments (reachable by construction), in the paper's
# three roles (a home pose, an industrial-painting pose, a near-singular pose: elbow almost
# stretched, q4 = -4 deg) and a four-waypoint trajectory. No ill-conditioned generated poses:
# they need the closed form (ikbench.pipeline.checks).

robot:
  name: iiwa14
  urdf: rtbdata:xacro/kuka_description/kuka_lbr_iiwa/urdf/lbr_iiwa_14_r820.urdf
  base_link: base_link
  tip_link: tool0
  # Near the home pose's joint vector (as the UR3's home is near its home pose); seeds LM and
  # starts the trajectory task.
  home_deg: [0.0, 25.0, 0.0, -65.0, 0.0, 85.0, 0.0]

poses:
  home:  # FK of q = [0, 30, 0, -60, 0, 90, 0] deg
    position: [0.609942, 0.0, 0.597513]
    rotation: [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]
  industrial_painting:  # FK of q = [40, 45, -20, -70, 30, 60, 10] deg
    position: [0.582982, 0.347230, 0.382113]
    rotation: [[-0.996414, -0.060690, 0.058960], [-0.043645, 0.965601, 0.256339], [-0.072489, 0.252847, -0.964787]]
  near_singular:  # FK of q = [10, 25, 0, -4, 0, 35, 0] deg; sigma_min(J) = 0.011 there
    position: [0.477268, 0.084155, 1.145548]
    rotation: [[0.431711, -0.173648, 0.885139], [0.076122, 0.984808, 0.156074], [-0.898794, 0.0, 0.438371]]

# A sequential trajectory task of four waypoints, each warm-started from the previous solution.
trajectory:
  waypoints:
    - name: initial_pose  # FK of q = [0, 35, 0, -70, 0, 75, 0] deg
      position: [0.627194, 0.0, 0.474266]
      rotation: [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]
    - name: intermediate_1  # FK of q = [30, 40, 0, -65, 0, 75, 30] deg
      position: [0.568320, 0.328120, 0.451931]
      rotation: [[-1, 0, 0], [0, 1, 0], [0, 0, -1]]
    - name: intermediate_2  # FK of q = [60, 30, 10, -80, -20, 70, 20] deg
      position: [0.260119, 0.529188, 0.467363]
      rotation: [[-0.557718, -0.797231, 0.231028], [-0.826224, 0.559849, -0.062640], [-0.079402, -0.225816, -0.970929]]
    - name: final_approach  # FK of q = [80, 50, 0, -50, 0, 80, 0] deg
      position: [0.124246, 0.704636, 0.434177]
      rotation: [[-0.173648, -0.984808, 0.0], [-0.984808, 0.173648, 0.0], [0.0, 0.0, -1.0]]
  rotation_tolerance: 1.0e-3
  runs: 2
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
  # the 8 runs and the three poses in one job per solver (shard 0000 of block
  # "home-near_singular"): fewer jobs for the tests (config/test.yaml exercises the shards)
  runs_per_shard: 8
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
  title: "ikbench: the paper's study on the KUKA LBR iiwa 14"
