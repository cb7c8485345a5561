"""Turning intent into robot goals, I/O-free: the workspace in robot coordinates, the distance-gated
preview/commit policy per phase (III-D) and the controller that sequences grasp and place."""
