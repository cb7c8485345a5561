"""``ahead markers``, ``ahead calibrate camera`` and ``ahead calibrate base``. Handlers import OpenCV and
the drivers when they run, so ``ahead --help`` stays fast."""

from __future__ import annotations

import argparse
from typing import Any

LAYOUT_HELP = "the marker layout YAML (configs/markers.yaml; `ahead markers --scene` writes one)"
SOURCE_HELP = "a camera: a device index (0), a URL / RTSP stream, a video file or a folder of images"


def add_parsers(sub: Any) -> None:
    markers = sub.add_parser(
        "markers", help="printable marker sheets (PDF/PNG at true scale) and the layout YAML of the objects"
    )
    which = markers.add_mutually_exclusive_group(required=True)
    which.add_argument("--layout", help="print the markers of this layout")
    which.add_argument("--scene", help="make a layout for this scene's objects (a marker on each of 5 faces)")
    markers.add_argument("--out", required=True, help="folder for the sheets (and markers.yaml with --scene)")
    markers.add_argument("--format", default="pdf,png", help="comma-separated: pdf, png (default both)")
    markers.add_argument("--paper", choices=["a4", "letter"], default="a4")
    markers.add_argument("--dpi", type=int, default=300, help="PNG resolution (PDF is vector-exact)")
    markers.add_argument("--dictionary", default="DICT_4X4_100", help="with --scene: the ArUco dictionary")
    markers.set_defaults(func=_markers)


def add_calibrate(csub: Any) -> None:
    """Register ``ahead calibrate camera`` and ``ahead calibrate base`` (the group is ahead/cli.py's)."""
    camera = csub.add_parser("camera", help="intrinsics from ChArUco views, with live coverage feedback")
    camera.add_argument("--source", required=True, help=SOURCE_HELP)
    camera.add_argument("--markers", required=True, help=LAYOUT_HELP)
    camera.add_argument("--out", required=True, help="the camera file to write (JSON)")
    camera.add_argument("--views", type=int, default=25, help="views to collect (default 25)")
    camera.add_argument(
        "--min-corners", type=int, default=12, help="ChArUco corners a view needs (default 12)"
    )
    camera.add_argument("--max-frames", type=int, default=3000, help="give up after this many frames")
    camera.set_defaults(func=_calibrate_camera)

    base = csub.add_parser(
        "base",
        help="the robot base in the world: a board at a known pose, or hand-eye with a board on the flange",
    )
    base.add_argument("--method", choices=["board", "hand-eye"], required=True)
    base.add_argument("--source", required=True, help=SOURCE_HELP)
    base.add_argument(
        "--camera", required=True, help="the camera file (`ahead calibrate camera`); gets T_base_cam"
    )
    base.add_argument(
        "--markers", required=True, help=LAYOUT_HELP + "; its board's origin/yaw_deg: where it lies"
    )
    base.add_argument(
        "--board-in-base",
        help="board: the table board's pose in the robot base, 'x,y,z,yaw_deg' (m, degrees); "
        "without it the pose is read by touching the board's origin, +x and +y points with the TCP",
    )
    base.add_argument(
        "--host", help="the UR controller (127.0.0.1: `ahead emulate ur10e`), to read TCP poses"
    )
    base.add_argument("--rtde-port", type=int, default=30004)
    base.add_argument("--poses", type=int, default=12, help="hand-eye: arm poses to collect (default 12)")
    base.add_argument(
        "--flange-board",
        help="hand-eye: the layout YAML of the board on the flange (default: the same board)",
    )
    base.add_argument("--out", required=True, help="a config YAML to write the `calibration:` block into")
    base.set_defaults(func=_calibrate_base)


def _markers(args: argparse.Namespace) -> int:
    from ahead.perception.sheets import run_markers

    return run_markers(args)


def _calibrate_camera(args: argparse.Namespace) -> int:
    from ahead.perception.camera_calibration import run_calibrate_camera

    return run_calibrate_camera(args)


def _calibrate_base(args: argparse.Namespace) -> int:
    from ahead.perception.base_calibration import run_calibrate_base

    return run_calibrate_base(args)
