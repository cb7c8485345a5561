"""A UR e-series controller emulator on 127.0.0.1: RTDE, secondary interface, dashboard and gripper socket."""
