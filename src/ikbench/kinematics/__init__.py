"""The arm and its poses: the robot model (FK, Jacobian, sigma_min), target poses, pose errors,
the search objective, closed-form UR inverse kinematics, angle wrapping, the URDF writer and the
compiled (numba) kernels. Imports nothing from the rest of the package."""
