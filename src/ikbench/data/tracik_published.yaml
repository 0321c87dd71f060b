# TRAC-IK's published results, transcribed from the TRAC-IK README (github.com/traclabs/trac_ik,
# README.md, the table "IK success and average speed as of TRAC-IK tag v1.5.1"; Beeson & Ames,
# Humanoids 2015, report v1.0.0's). Their protocol: 10,000 random reachable joint configurations
# per chain, full pose at 1e-5 per Cartesian axis, 5 ms timeout, every query seeded at the
# nominal pose midway between the joint limits. Times are *averages* over successful and
# unsuccessful runs (ms), on their machine. Keys: names of our robots registry; only robots the
# README also covers.
source: >-
  TRAC-IK README (github.com/traclabs/trac_ik), table "IK success and average speed as of
  TRAC-IK tag v1.5.1": 10,000 random reachable configurations per chain, 1e-5 per axis, 5 ms
  timeout, nominal seed; mean time over successes and failures, their machine
version: v1.5.1
robots:
  UR3:    {chain: "Universal UR3", dofs: 6, success: 0.9860, mean_ms: 0.45}
  UR5:    {chain: "UR5", dofs: 6, success: 0.9917, mean_ms: 0.37}
  UR10:   {chain: "UR10", dofs: 6, success: 0.9933, mean_ms: 0.36}
  iiwa14: {chain: "KUKA LBR iiwa 14 R820", dofs: 7, success: 0.9992, mean_ms: 0.28}
  panda:  {chain: "Franka Emika Panda", dofs: 7, success: 0.9988, mean_ms: 0.37}
