"""Perception (paper III-A): ArUco object tracking and ChArUco calibration, so the twin matches the table.

Frames: OpenCV's camera frame (x right, y down, z forward), the robot base (right-handed, z up) and the
headset world (Unity, docs/protocol.md). A camera's pose is kept in the robot base (``T_base_cam``);
object poses go camera -> base -> headset world through the service's ``calibration`` block
(``ahead.core.frames.Calibration``), the same map the robot uses.

- ``layout``: the marker layout of the objects and the board (``configs/markers.yaml``);
- ``intrinsics``: a camera's K, distortion and image size, and its file;
- ``transforms``: 4x4 poses and the body-frame conventions between the object frame and Unity.
"""
