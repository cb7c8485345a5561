"""Universal Robots e-series: RTDE, dashboard, URScript, Robotiq gripper, and a controller emulator."""
