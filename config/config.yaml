# ikbench: the paper reproduction (Caballero-Mora et al., Appl. Syst. Innov. 2026, 9(7), 140).
# Every key is described, typed and defaulted in workflow/schemas/config.schema.yaml.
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

# Sections 3.7-3.8. The search fitness is ||e_p||^2 + ||e_R||^2 + penalty(sigma_min(J)).
objective:
  penalty: barrier        # none | barrier (eq. 15: + eta if sigma_min < eps) | smooth (eq. 16-17: + eta / (sigma_min + eps))
  eta: 1000.0
  eps: 1.0e-4

# Section 4.1 / 6: the Levenberg-Marquardt baseline.
lm:
  mu0: 1.0e-3
  mu_decrease: 0.1
  mu_increase: 10.0
  tolerance: 1.0e-8
  max_iterations: 100
  singular_penalty: 1000.0
  singular_eps: 1.0e-4
