"""Perception (paper III-A): ArUco object tracking and ChArUco calibration, so the twin matches the table.

Frames: OpenCV's camera frame (x right, y down, z forward), the robot base (right-handed, z up) and the
headset world (Unity, docs/protocol.md). A camera's pose is kept in the robot base (``T_base_cam``);
object poses go camera -> base -> headset world through the service's ``calibration`` block
(``ahead.core.frames.Calibration``), the same map the robot uses.

- ``layout``: the marker layout of the objects and the board (``configs/markers.yaml``); ``sheets``
  prints it at true scale (``ahead markers``);
- ``intrinsics``: a camera's K, distortion and image size, and its file; ``sources``: frames from a
  device, a stream, a video or a folder;
- ``transforms``: 4x4 poses and the body-frame conventions between the object frame and Unity;
- ``aruco``: OpenCV's detectors; ``pose``: an object's pose from its visible markers; ``tracker``:
  poses over time and the scene; ``runtime``: the perception thread and its place in the service;
- calibration: ``camera_calibration`` (``ahead calibrate camera``), ``base_calibration`` (``ahead
  calibrate base``) with ``board_views``, ``board_placement``, ``hand_eye``, ``tcp`` and
  ``calibration_block``;
- ``render``: MuJoCo renders of marker scenes, for tests and benchmarks.
"""
