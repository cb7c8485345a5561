"""Robot motion, I/O-free: UR10e kinematics (Pinocchio), jerk-limited online trajectories (Ruckig), the
workspace box and the motion primitives (hover, grasp, place) shared by every robot plugin."""
