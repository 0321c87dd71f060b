# Paper reference values for the report's "paper" columns (package data; read at run time
# instead of ../shared). Copied verbatim from the project's shared/paper/reference.yaml, whose
# provenance comment follows unchanged; the `captions` and `report` sections at the bottom were
# added for the report: captions are the paper's own table and figure captions, transcribed from
# the same extracted text (000_14908128ff6d51eb.txt). One edit to the copied part: the value of
# objective.lm_cost_eq19 is quoted (unquoted, its leading '|' is not valid YAML).
#
# Facts and figures transcribed from the paper in 000_14908128ff6d51eb.txt
# (Caballero-Mora et al., "UR3 Collaborative Robot Inverse Kinematics Using Metaheuristic
# Optimization: A Unified Comparative and Experimental Evaluation", Appl. Syst. Innov. 2026, 9(7), 140).
#
# The text extraction of the paper lost every minus sign in its tables and formulas.
# The signs below were restored and checked by forward kinematics with the official UR3
# DH table: FK of the paper's Table 7 joint vectors gives the Table 4 poses to 1e-4 m, and
# FK of the joint vectors in Tables 9, 11, 13 reproduces every Table 14 MSE to 3 digits and
# the Table 8/10/12 "best objective" column (see `checks` at the bottom).
# Angles are in degrees unless a key says rad; lengths in metres.

robot:
  name: UR3
  convention: standard DH, A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i), theta_i = q_i
  a_m:       [0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0]
  alpha_rad: [1.5707963267948966, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
  d_m:       [0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819]
  joint_limits_rad: [-3.141592653589793, 3.141592653589793]   # every joint, eq. (20)
  source: Table 2 and the Universal Robots DH article cited as [44]

poses:   # Table 4 (position in m, rotation matrix row by row, axis-angle vector in degrees)
  home:
    p: [0.2954, -0.1104, 0.3131]
    R: [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]
    axis_angle_deg: [127.28, -127.28, 0.00]
  industrial_painting:
    p: [0.2954, -0.1104, 0.4789]
    R: [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    axis_angle_deg: [-69.28, 69.28, -69.28]
  near_singular:
    p: [0.2954, -0.1104, 0.6380]
    R: [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]
    axis_angle_deg: [-69.28, 69.28, -69.28]

objective:   # Sections 3.5-3.9
  reported_objective: f_pose(q) = sqrt(||e_p||^2 + ||e_R||^2), e_p = p_d - p(q), e_R = vec(R_d - R(q)) (9 entries)
  note_reported_objective: >
    Eq. (18) prints ||e_p||^2 + ||e_R||^2, but the numbers in Tables 8, 10, 12 are its square
    root: FK of the Table 9/11/13 joint vectors gives exactly the tabulated best objectives only
    with the square root (e.g. GWO home: sum of squares 0.0040, root 0.063 = Table 8).
  barrier_eq15: f(q) + eta if sigma_min(J(q)) < eps, with eta = 1000, eps = 1e-4
  smooth_eq16_17: F_search(q) = ||e_p||^2 + ||e_R||^2 + eta / (sigma_min(J(q)) + eps), eta = 1000, eps = 1e-4
  note_smooth: >
    Taken literally, eta/(sigma_min+eps) with eta = 1000 is about 1e4 for a typical UR3 pose and
    swamps the pose error (at most about 9): a minimiser then ignores the target and maximises
    sigma_min. The paper's own solutions do not look like that, so which penalty its Monte Carlo
    runs used cannot be told from the text.
  mse_eq27: MSE = mean over the 16 entries of (T_d - T(q))^2   # equals f_pose^2 / 16
  lm_cost_eq19: "||e_p|| + ||e_o|| + Omega if sigma_min < eps, Omega = 1000"
  lm_orientation_error_eq14: e_o = 0.5 * (n x n_d + s x s_d + a x a_d), columns of R(q) = [n s a], R_d = [n_d s_d a_d]
  jacobian: geometric, 6x6, column k = [z_{k-1} x (o_6 - o_{k-1}); z_{k-1}], frames from T_0k, base frame

lm:   # Sections 4.1 and 6
  update: q_{k+1} = q_k + (J^T J + mu I)^-1 J^T e
  mu0: 1.0e-3
  mu_on_improvement: 0.1    # multiply
  mu_on_failure: 10.0       # multiply
  tolerance: 1.0e-8         # on the error norm
  results:   # Section 6 and Table 7
    home:                {iterations: 8, residual: 2.73e-13, time_s: 0.0563, q_deg: [0.3788, -89.0745, -91.0512, -89.8745, 89.9998, 0.3788]}
    industrial_painting: {iterations: 6, residual: 9.02e-13, time_s: 0.0123, q_deg: [0.5246, -89.8211, -90.7025, 0.5236, 89.4754, 0.0000]}
    near_singular:       {iterations: 7, residual: 1.90e-11, time_s: 0.0128, q_deg: [0.5245, -111.4839, -13.8220, -54.6941, 89.4755, 0.0000]}

protocol:   # Sections 4.2 and 5
  population: 30
  max_iterations: 500
  stagnation_iterations: 300      # stop after this many iterations without improvement of the best
  runs_per_solver_and_pose: 1000
  pairing: run index i is paired across solvers (Friedman, Wilcoxon)
  hardware: MATLAB R2024b, Intel Core i7 3.4 GHz, 32 GB RAM, Windows 11

hyperparameters:   # Table 3, "tuned via wrapper PSO" over a validation set of target poses
  PSO:  {w_max: 0.9, w_min: 0.4, c1: 1.8, c2: 2.0}
  GWO:  {a: "linear 2 -> 0"}
  GA:   {pc: 0.85, pm: 0.05, note: mutation applied to a randomly selected subset of genes}
  JADE: {F: 0.5, Cr: 0.9, p: 0.05}
  ALO:  {random_walk_length: 500, elite_ratio: 0.1}

normality:   # Table 5: Shapiro-Wilk p, Anderson-Darling p, verdict at 0.05
  home:
    GWO:  [2.19e-7, 3.18e-5, rejected]
    GA:   [1.42e-5, 3.97e-5, rejected]
    JADE: [1.76e-2, 4.48e-2, rejected]
    ALO:  [2.61e-10, 4.42e-14, rejected]
    PSO:  [2.03e-9, 4.35e-7, rejected]
  industrial_painting:
    GWO:  [2.55e-11, 9.89e-15, rejected]
    GA:   [7.00e-2, 5.90e-2, not rejected]
    JADE: [1.13e-1, 3.06e-1, not rejected]
    ALO:  [2.58e-16, 6.39e-24, rejected]
    PSO:  [3.44e-3, 3.78e-4, rejected]
  near_singular:
    GWO:  [3.46e-10, 1.19e-12, rejected]
    GA:   [2.33e-5, 1.54e-5, rejected]
    JADE: [1.72e-1, 7.35e-1, not rejected]
    ALO:  [2.46e-18, "<1e-300", rejected]
    PSO:  [7.32e-3, 3.61e-3, rejected]

levene_median:   # Table 6: statistic, p
  home: [231.72, 9.34e-183]
  industrial_painting: [699.03, "<1e-300"]
  near_singular: [899.25, "<1e-300"]

summary:   # Tables 8, 10, 12: best, mean, std of the objective; mean, std of time (s) over 1000 runs
  home:
    GWO:  [0.063, 0.354, 0.130, 0.79, 0.86]
    GA:   [0.110, 0.293, 0.058, 31.82, 0.89]
    JADE: [0.116, 0.500, 0.134, 0.08, 0.78]
    ALO:  [0.078, 0.652, 0.227, 28.73, 0.81]
    PSO:  [0.115, 0.439, 0.127, 0.68, 0.84]
  industrial_painting:
    GWO:  [0.081, 0.308, 0.111, 0.77, 0.85]
    GA:   [0.080, 0.235, 0.051, 31.43, 0.83]
    JADE: [0.093, 0.396, 0.109, 0.08, 0.79]
    ALO:  [0.074, 0.520, 0.275, 28.37, 0.86]
    PSO:  [0.112, 0.360, 0.095, 0.60, 0.82]
  near_singular:
    GWO:  [0.092, 0.346, 0.131, 0.80, 1.43]
    GA:   [0.115, 0.267, 0.060, 29.63, 1.62]
    JADE: [0.115, 0.438, 0.122, 0.10, 1.36]
    ALO:  [0.026, 0.542, 0.318, 28.64, 1.47]
    PSO:  [0.124, 0.422, 0.112, 0.60, 1.35]

best_q_deg:   # Tables 9, 11, 13: joint vector of each solver's best run
  home:
    GWO:  [-0.4515, -180.0000, 91.0766, 177.4445, 88.7948, -0.3674]
    GA:   [12.5839, -81.3681, -103.8308, -83.8939, 93.0849, 14.0764]
    JADE: [130.6753, -19.5547, -105.9520, 34.3815, -87.9702, -50.9011]
    ALO:  [-8.3015, -87.8737, -107.4880, -73.8934, 89.8572, -8.4528]
    PSO:  [-1.0581, 180.0000, 71.5573, 15.6146, -90.8973, -180.0000]
  industrial_painting:
    GWO:  [-0.9086, -123.4860, -7.9025, 130.8392, -91.7038, -180.0000]
    GA:   [106.6521, -61.6862, -14.3451, 78.0455, 18.2001, 176.8703]
    JADE: [100.6250, -18.2512, -102.0454, -56.7382, -9.3244, -1.8061]
    ALO:  [14.1237, -69.2467, -102.6699, -8.1045, 75.6382, -0.0234]
    PSO:  [137.7386, -89.3839, 68.2872, 19.9499, 47.5760, 180.0000]
  near_singular:
    GWO:  [102.5226, -39.5471, -63.2496, -70.1929, -11.7954, -6.8056]
    GA:   [-16.4167, -135.8283, 35.4605, -82.3065, 104.5791, -2.2658]
    JADE: [114.2960, -28.6624, -79.7585, -75.9005, -24.4211, 2.4459]
    ALO:  [2.3117, -102.8410, -35.9216, -40.7895, 87.5224, 0.0451]
    PSO:  [99.9671, -43.7360, -58.4910, -80.7461, -9.5926, -0.7148]

mse:   # Table 14, MSE of the best solutions (eq. 27)
  home:                {GWO: 2.494e-4, ALO: 3.835e-4, GA: 7.580e-4, PSO: 8.216e-4, JADE: 8.356e-4}
  industrial_painting: {GWO: 4.134e-4, ALO: 3.449e-4, GA: 3.990e-4, PSO: 7.799e-4, JADE: 5.394e-4}
  near_singular:       {GWO: 5.288e-4, ALO: 4.307e-5, GA: 8.330e-4, PSO: 9.666e-4, JADE: 8.306e-4}

friedman:   # Table 15: chi2 (df = 4), p, mean ranks (lower is better); Wilcoxon signed-rank + Holm: 10/10 pairs significant everywhere
  home:
    objective: {chi2: 1807.4408, p: 0.0, ranks: {GA: 1.640, GWO: 2.294, PSO: 3.098, JADE: 3.649, ALO: 4.319}}
    time:      {chi2: 3812.9032, p: 0.0, ranks: {JADE: 1.000, PSO: 2.373, GWO: 2.627, ALO: 4.000, GA: 5.000}}
  industrial_painting:
    objective: {chi2: 1177.5544, p: 1.1695e-253, ranks: {GA: 1.709, GWO: 2.596, PSO: 3.282, JADE: 3.572, ALO: 3.841}}
    time:      {chi2: 3827.3800, p: 0.0, ranks: {JADE: 1.000, PSO: 2.315, GWO: 2.685, ALO: 4.000, GA: 5.000}}
  near_singular:
    objective: {chi2: 899.6520, p: 1.9818e-193, ranks: {GA: 1.819, GWO: 2.688, PSO: 3.406, JADE: 3.517, ALO: 3.570}}
    time:      {chi2: 3831.3176, p: 0.0, ranks: {JADE: 1.001, PSO: 2.293, GWO: 2.706, ALO: 4.002, GA: 4.998}}
  smallest_posthoc: near_singular objective, JADE vs PSO, p_Holm = 2.07e-3

execution_error_gwo:   # Table 16, desired pose vs pose measured on the physical UR3 (GWO solutions)
  home:                {translation_mm: 41.17, rotation_deg: 1.91}
  industrial_painting: {translation_mm: 76.75, rotation_deg: 0.97}
  near_singular:       {translation_mm: 84.92, rotation_deg: 1.64}

simulated_vs_physical:   # Table 17: pose in RoboDK (p1, axis-angle deg) vs on the physical robot (p2)
  home:                {p1: [0.319989, -0.114642, 0.280354], r1: [125.858, -126.022, -0.329], p2: [0.319991, -0.114713, 0.28034], r2: [126.54, -125.319, -0.346]}
  industrial_painting: {p1: [0.35506, -0.113595, 0.430726], r1: [-70.051, 69.105, -69.426], p2: [0.35506, -0.113671, 0.430711], r2: [-70.044, 69.117, -68.437]}
  near_singular:       {p1: [0.222854, -0.122184, 0.595465], r1: [-70.68, 69.755, -67.966], p2: [0.222861, -0.122257, 0.595442], r2: [-70.667, 69.769, -67.958]}

trajectory:   # Tables 18-20, sequential GWO task; signs restored by FK of the Table 20 joint vectors
  waypoints:
    - {name: initial pose,   p: [0.2954, -0.1104, 0.3131], R: [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]}
    - {name: intermediate 1, p: [0.1104, 0.2964, 0.3131],  R: [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]}
    - {name: intermediate 2, p: [-0.2130, 0.1928, 0.4789], R: [[0.9959, -0.0904, 0], [0, 0, 1], [-0.0904, -0.9959, 0]]}
    - {name: final approach, p: [-0.3838, -0.0408, 0.2462], R: [[-0.3857, 0.7348, -0.5578], [0.9226, 0.3072, -0.2332], [0, -0.6045, -0.7965]]}
  note_R3: the paper prints the (3,2) entry of waypoint 3 as 1; -0.9959 makes the matrix a rotation
  mse: [2.49e-4, 2.44e-3, 9.70e-5, 1.37e-3]   # Table 19
  q_deg:   # Table 20
    - [-10.4824, -180.0000, 88.7667, 180.0000, 91.2135, -8.8597]
    - [-180.0000, 3.6097, -93.7201, 180.0000, 89.9969, -180.0000]
    - [180.0000, -90.9639, -84.6565, -0.8739, -1.1459, 2.5511]
    - [-5.6293, -48.4599, 106.6198, 180.0000, -75.6797, -23.2181]
  note_mse_pose1: >
    Table 19's first MSE equals Table 14's GWO home value; FK of Table 20's first joint vector gives
    5.0e-4 instead. The other three rows agree with FK of Table 20 to within rounding.

checks:   # what FK with the DH table above gives for the paper's own joint vectors (rounded)
  table7_home_fk_p: [0.2954, -0.1104, 0.3132]
  table9_gwo_home: {f_pose: 0.0632, mse: 2.494e-4, translation_mm: 42.1, rotation_deg: 1.91}
  table13_alo_near_singular: {f_pose: 0.0263, mse: 4.309e-5}

captions:   # the paper's captions, verbatim (minus signs restored where the extraction lost them)
  tables:
    2: UR3 Denavit-Hartenberg parameters used in this study.
    3: Tuned hyperparameters of the metaheuristic solvers (obtained via wrapper PSO).
    4: Desired End-Effector poses for the experimental evaluation.
    5: Normality diagnostic tests for the objective-function values obtained from 1000 Monte Carlo runs per solver and task pose.
    6: Levene's test for homogeneity of variance across algorithms for each task pose.
    7: Joint configuration q (deg) obtained by LM.
    8: Performance summary for the home configuration (1000 runs per solver).
    9: Articular configuration q (deg) for Home Pose.
    10: Performance summary for the industrial painting configuration (1000 runs per solver).
    11: Articular configuration q (deg) for Industrial Painting Pose.
    12: Performance summary for the near-singular configuration (1000 runs per solver).
    13: Articular configuration q (deg) for Near-singularity Pose.
    14: Mean Squared Error (MSE) for the tested poses.
    15: Summary of Friedman tests and mean-rank orderings for objective and runtime, computed from 1000 paired runs per solver and per pose. Lower mean rank indicates better performance.
    16: Physical execution error for the three static poses using the GWO solver.
    17: Comparison between the obtained poses in RoboDK (p1) and the physical poses obtained in the UR3 robot (p2) using the GWO solver.
    18: Sequential task-space poses for GWO trajectory validation.
    19: Mean Squared Error (MSE) achieved by the GWO solver during the trajectory task.
    20: Articular configurations q (deg) for the sequential trajectory task computed by the GWO solver.
  figures:
    3: Histograms of the objective-function values obtained from 1000 Monte Carlo runs per solver and task pose. The plots illustrate the empirical distributional behavior used to support the statistical-test selection.
    4: Q-Q plots of the objective-function values obtained from 1000 Monte Carlo runs per solver and task pose. The plots provide a visual assessment of deviations from normality and complement the Shapiro-Wilk and Anderson-Darling tests.
    5: RoboDK simulation of the joint configurations obtained with the LM algorithm for the home, industrial painting, and near-singular poses.
    6: Integrated statistical comparison of the objective-function values obtained from 1000 Monte Carlo runs per solver and task pose. Boxes represent the interquartile range, horizontal lines indicate the median, markers (triangles-red line) indicate the mean, and whiskers show the minimum and maximum values.
    7: Physical UR3 validation of the joint configurations obtained with GWO for the home, industrial painting, and near-singular poses.
    8: Sequential trajectory validation of the GWO solver on the physical UR3 robot. The images (a-d) show the progressive poses during the continuous task execution, confirming kinematic stability and tracking accuracy.

report:   # how the report lines the paper up with the reproduction
  citation: "Caballero-Mora et al., Appl. Syst. Innov. 2026, 9(7), 140"
  references:   # the paper's own numbering, cited by the report's sentences
    barrier_equation: "15"
    smooth_equation: "16–17"
    hyperparameter_table: "3"
    summary_tables: ["8", "10", "12"]
  solvers: [GWO, GA, JADE, ALO, PSO]            # the paper's row order in Tables 5, 8-14
  poses: [home, industrial_painting, near_singular]
  pose_labels: {home: Home configuration, industrial_painting: Industrial painting, near_singular: Near-singularity}
  physical_solver: GWO      # Tables 16, 17 and Figures 7, 8 use GWO's solutions
  trajectory_solver: GWO    # Tables 19, 20
  wilcoxon_pairs_significant: 10   # "10/10 significant pairs" for both metrics in every pose
  summary_columns: [best, mean, std, time_mean, time_std]   # order of the `summary` lists
  # Table 3 in our parameter names (config solvers.<name>.hyperparameters), for the paper column
  # of our Table 3. GWO's "a: linear 2 -> 0" is a_initial 2 decreasing linearly to a_final 0;
  # JADE's F and Cr are the initial means mu_F0 and mu_CR0 of JADE's adaptive F and CR; ALO's
  # random-walk length 500 equals T_max (one walk step per iteration), not a parameter of ours.
  hyperparameters_as_ours:
    PSO: {w_max: 0.9, w_min: 0.4, c1: 1.8, c2: 2.0}
    GWO: {a_initial: 2.0, a_final: 0.0}
    GA: {pc: 0.85, pm: 0.05}
    JADE: {mu_F0: 0.5, mu_CR0: 0.9, p: 0.05}
    ALO: {elite_ratio: 0.1}
