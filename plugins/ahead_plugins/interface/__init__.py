"""The built-in interfaces: how the operator tells the robot what to do (the headset, UI, Dwell, follow)."""
