"""Latency of the perception's per-frame work: ArUco detection and the objects' poses (joint PnP) for ten
marker cuboids in a 1280x720 frame, as the perception thread does it
(``estimate_poses(detect_markers(detector, image), layout, intrinsics)``).

Frames are MuJoCo renders (``ahead.perception.render``): the tabletop's six objects plus four more
(a marker on each face but the bottom, ``rig_layout``), from a few camera poses 0.9-1.0 m from the
table centre looking down at 45-60 degrees. Each pose is rendered once; the timed loop then cycles over
the rendered frames (rendering is not timed). Per frame, in the same loop (interleaved, so the load
of a shared machine weighs on all alike):

1. detection with the project's detector (``marker_detector``: sub-pixel corner refinement), grey
   conversion included;
2. the poses of the objects from those detections (``estimate_poses``, no priors);
3. baselines: the same detector on the frame at half resolution (640x360, resized beforehand), and an
   ``ArucoDetector`` without corner refinement on the full frame.

Also reported, from the first pass over each frame: objects with a pose (of 10) and their errors
against the rendered truth (translation mm, rotation degrees).

    python bench/perception.py [--frames 100] [--threads N] [--out bench/results/perception.json]
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported (ahead.perception.render)

import cv2  # noqa: E402
from _machine import cpu_model, write_result  # noqa: E402

from ahead.config import load_config  # noqa: E402
from ahead.core.scene import Scene  # noqa: E402
from ahead.perception.aruco import detect_markers, dictionary, marker_detector  # noqa: E402
from ahead.perception.layout import MarkerLayout  # noqa: E402
from ahead.perception.render import MarkerScene, look_at, rig_layout  # noqa: E402
from ahead.perception.transforms import make_pose, rotation_angle_deg  # noqa: E402
from ahead.scene_io import load_scene  # noqa: E402

SCENE = ROOT / "configs" / "scenes" / "tabletop.yaml"
SIZE = (1280, 720)
FOVY_DEG = 45.0
# Four more objects in the headset world (Unity: x right, y up, z forward), in the free spots of the
# tabletop: id, (x, z), size (x, y, z), yaw about up (degrees).
EXTRA = (
    ("purple_box", (-0.32, 0.20), (0.050, 0.070, 0.050), 20.0),
    ("orange_box", (0.32, 0.05), (0.060, 0.050, 0.060), -35.0),
    ("brown_box", (0.10, -0.30), (0.045, 0.100, 0.045), 50.0),
    ("pink_box", (-0.25, -0.32), (0.055, 0.060, 0.040), -15.0),
)
# Camera poses: (distance m, azimuth deg about the base z from +x, elevation deg).
CAMERAS = ((0.9, 180.0, 50.0), (0.95, 205.0, 55.0), (1.0, 0.0, 45.0), (0.9, 330.0, 60.0), (0.95, 150.0, 50.0))


def ten_objects() -> tuple[MarkerLayout, dict[str, np.ndarray], np.ndarray]:
    """The layout, each object's T_base_Or (through the default calibration) and the table centre."""
    cal = load_config(ROOT / "configs" / "default.yaml").calibration.build()
    objects = list(load_scene(SCENE).objects)
    for name, (x, z), size, yaw in EXTRA:
        half = math.radians(yaw) / 2
        objects.append(
            Scene.cuboid(name, (x, size[1] / 2, z), size, (0.0, math.sin(half), 0.0, math.cos(half)))
        )
    layout = rig_layout({o.id: tuple(o.size) for o in objects})
    poses = {
        o.id: make_pose(cal.rotation_to_robot(o.rotation), cal.point_to_robot(o.position)) for o in objects
    }
    centre = np.mean([t[:3, 3] for t in poses.values()], axis=0)
    centre[2] = 0.0
    return layout, poses, centre


def camera_pose(centre: np.ndarray, distance: float, azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    a, e = math.radians(azimuth_deg), math.radians(elevation_deg)
    eye = centre + distance * np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    return look_at(eye, centre)


def stats(ns: list[int]) -> dict[str, float]:
    ms = np.asarray(ns, dtype=np.float64) / 1e6
    return {
        "n": len(ms),
        "p50_ms": round(float(np.percentile(ms, 50)), 3),
        "p90_ms": round(float(np.percentile(ms, 90)), 3),
        "p99_ms": round(float(np.percentile(ms, 99)), 3),
        "max_ms": round(float(ms.max()), 3),
    }


def render_frames(
    layout: MarkerLayout, poses: dict[str, np.ndarray], cameras: list[np.ndarray]
) -> tuple[list[np.ndarray], Any, list[float]]:
    """One BGR frame per camera pose, the rendered camera's intrinsics and each render's seconds."""
    with MarkerScene(layout, poses, image_size=SIZE, fovy_deg=FOVY_DEG) as scene:
        frames, seconds = [], []
        for cam in cameras:
            t0 = time.perf_counter()
            frames.append(scene.render(cam))
            seconds.append(time.perf_counter() - t0)
        return frames, scene.intrinsics(), seconds


def pose_part(detections: Any, layout: MarkerLayout, intrinsics: Any) -> Any:
    """The objects' poses from one frame's detections: the project's estimator (ahead.perception.pose)."""
    from ahead.perception.pose import estimate_poses

    return estimate_poses(detections, layout, intrinsics)


def accuracy(
    frames: list[np.ndarray],
    cameras: list[np.ndarray],
    layout: MarkerLayout,
    intrinsics: Any,
    poses: dict[str, np.ndarray],
    detector: Any,
) -> dict[str, Any]:
    """Per frame: markers found, objects with a pose, and the pose errors against the rendered truth."""
    per_frame: list[dict[str, Any]] = []
    trans_mm: list[float] = []
    rot_deg: list[float] = []
    for frame, t_base_cam in zip(frames, cameras, strict=True):
        det = detect_markers(detector, frame)
        result = pose_part(det, layout, intrinsics)
        for name, p in result.poses.items():
            est = t_base_cam @ p.T_cam_obj
            trans_mm.append(1000.0 * float(np.linalg.norm(est[:3, 3] - poses[name][:3, 3])))
            rot_deg.append(rotation_angle_deg(est, poses[name]))
        per_frame.append(
            {
                "markers": len(det),
                "objects_with_pose": len(result.poses),
                "refused": dict(result.refused),
            }
        )
    return {
        "per_frame": per_frame,
        "objects_with_pose_min": min(f["objects_with_pose"] for f in per_frame),
        "translation_mm_median": round(float(np.median(trans_mm)), 2),
        "translation_mm_max": round(float(np.max(trans_mm)), 2),
        "rotation_deg_median": round(float(np.median(rot_deg)), 2),
        "rotation_deg_max": round(float(np.max(rot_deg)), 2),
    }


def scene_latency(
    layout: MarkerLayout, poses: dict[str, np.ndarray], camera: np.ndarray, updates: int, work: Path
) -> dict[str, Any]:
    """Camera to scene, end to end: a service whose camera plays a rendered sequence (one box sliding
    2 cm a frame, so every frame is a scene update) at 15 fps; per update, the time from the frame's
    capture (the camera plugin's stamp) to the moved scene sent to the clients (``Perception.latencies_ms``),
    with a headset client connected."""
    import asyncio

    from ahead.client import HeadsetClient
    from ahead.server import Service

    cal = load_config(ROOT / "configs" / "default.yaml").calibration.build()
    frames = work / "frames"
    frames.mkdir(parents=True, exist_ok=True)
    moving = "purple_box"
    start = poses[moving].copy()
    with MarkerScene(layout, poses, image_size=SIZE, fovy_deg=FOVY_DEG) as scene:
        for k in range(updates + 5):
            t = start.copy()
            t[:3, 3] += cal.direction_to_robot([0.02 * k, 0.0, 0.0])
            scene.move(moving, t)
            cv2.imwrite(str(frames / f"{k:04d}.png"), scene.render(camera))
        scene.intrinsics().with_pose(camera).save(work / "camera.json")
    (work / "markers.yaml").write_text(layout.dump())
    objects = []
    for name, t in poses.items():
        size = layout.objects[name].size
        objects.append(
            Scene.cuboid(
                name, cal.point_to_headset(t[:3, 3]), size, cal.rotation_to_headset(np.array(_quat(t)))
            )
        )
    config = load_config(
        ROOT / "configs" / "default.yaml",
        {
            "server.port": 0,
            "recording.enabled": False,
            "perception": {
                "camera": {"type": "opencv", "source": str(frames), "fps": 15.0},
                "intrinsics": str(work / "camera.json"),
                "markers": str(work / "markers.yaml"),
                "rate_hz": 30.0,
            },
        },
    )

    async def run() -> list[float]:
        # a headset client connected, so each update goes out over a real socket
        async with (
            Service(config, scene=Scene(objects=tuple(objects))) as service,
            HeadsetClient(service.url),
        ):
            perception = service.perception
            assert perception is not None
            await asyncio.to_thread(perception.thread.ended.wait, 120.0)
            await asyncio.sleep(0.5)  # the last frames' updates
            return list(perception.latencies_ms)

    latencies = asyncio.run(run())
    ms = np.asarray(latencies[1:])  # the first update is the whole scene's first poses
    return {
        "updates": int(ms.size),
        "capture_to_scene_ms": {
            "p50": round(float(np.percentile(ms, 50)), 2),
            "p99": round(float(np.percentile(ms, 99)), 2),
            "max": round(float(ms.max()), 2),
        },
    }


def _quat(t: np.ndarray) -> list[float]:
    from ahead.core.geometry import matrix_to_quat

    return [float(v) for v in matrix_to_quat(t[:3, :3])]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=100, help="timed frames (cycling over the camera poses)")
    ap.add_argument("--warmup", type=int, default=10)
    ap.add_argument("--updates", type=int, default=40, help="scene updates timed camera-to-scene")
    ap.add_argument("--threads", type=int, help="cv2.setNumThreads (default: OpenCV's, as the service runs)")
    ap.add_argument("--out", type=Path, default=ROOT / "bench" / "results" / "perception.json")
    args = ap.parse_args()
    if args.threads is not None:
        cv2.setNumThreads(args.threads)

    layout, poses, centre = ten_objects()
    cameras = [camera_pose(centre, *c) for c in CAMERAS]
    frames, intrinsics, render_s = render_frames(layout, poses, cameras)
    halves = [cv2.resize(f, (SIZE[0] // 2, SIZE[1] // 2), interpolation=cv2.INTER_AREA) for f in frames]

    detector = marker_detector(layout)
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_NONE
    no_refine = cv2.aruco.ArucoDetector(dictionary(layout.dictionary), params)

    acc = accuracy(frames, cameras, layout, intrinsics, poses, detector)

    times: dict[str, list[int]] = {k: [] for k in ("detect", "pose", "detect_and_pose", "half", "no_refine")}

    def timed(key: str, fn: Callable[[], Any]) -> Any:
        t0 = time.perf_counter_ns()
        out = fn()
        times[key].append(time.perf_counter_ns() - t0)
        return out

    load_before = os.getloadavg()
    for i in range(args.warmup + args.frames):
        k = i % len(frames)
        frame = frames[k]
        det = timed("detect", lambda: detect_markers(detector, frame))  # noqa: B023
        timed("pose", lambda: pose_part(det, layout, intrinsics))  # noqa: B023
        times["detect_and_pose"].append(times["detect"][-1] + times["pose"][-1])
        timed("half", lambda: detect_markers(detector, halves[k]))  # noqa: B023
        timed("no_refine", lambda: detect_markers(no_refine, frame))  # noqa: B023
        if i == args.warmup - 1:
            for v in times.values():
                v.clear()
    load_after = os.getloadavg()

    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        latency = scene_latency(layout, poses, cameras[0], args.updates, Path(tmp))

    s = {k: stats(v) for k, v in times.items()}
    result: dict[str, Any] = {
        "benchmark": "perception per frame: ArUco detection + joint-PnP poses of 10 objects, 1280x720",
        "machine": {
            "cpu": cpu_model(),
            "arch": platform.machine(),
            "cores": os.cpu_count(),
            "python": platform.python_version(),
            "opencv": cv2.__version__,
            "opencv_threads": cv2.getNumThreads(),
            "load_average_1m_before_after": [round(load_before[0], 2), round(load_after[0], 2)],
        },
        "frames": {
            "image_size": list(SIZE),
            "fovy_deg": FOVY_DEG,
            "camera_poses": [
                dict(zip(("distance_m", "azimuth_deg", "elevation_deg"), c, strict=True)) for c in CAMERAS
            ],
            "objects": len(poses),
            "markers_in_layout": sum(len(o.markers) for o in layout.objects.values()),
            "render_s_per_pose": [round(v, 3) for v in render_s],
            "timed_frames": args.frames,
            "warmup": args.warmup,
        },
        "detect": s["detect"],
        "pose": s["pose"],
        "detect_and_pose": s["detect_and_pose"],
        "baseline_detect_half_resolution": s["half"],
        "baseline_detect_no_corner_refinement": s["no_refine"],
        "ratio_detect_full_over_half_p50": round(s["detect"]["p50_ms"] / s["half"]["p50_ms"], 2),
        "ratio_detect_subpix_over_no_refinement_p50": round(
            s["detect"]["p50_ms"] / s["no_refine"]["p50_ms"], 2
        ),
        "accuracy": acc,
        "camera_to_scene": latency,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
    }

    print(
        f"machine: {result['machine']['cpu']}, {os.cpu_count()} cores, OpenCV {cv2.__version__} "
        f"({cv2.getNumThreads()} threads), load {load_before[0]:.2f} at start"
    )
    print(
        f"{len(poses)} objects, {len(frames)} camera poses rendered at {SIZE[0]}x{SIZE[1]} "
        f"({', '.join(f'{v:.2f}' for v in render_s)} s), {args.frames} timed frames\n"
    )
    print(f"{'ms':>40} {'p50':>8} {'p90':>8} {'p99':>8} {'max':>8}")
    for key, label in (
        ("detect", "detection (sub-pixel), 1280x720"),
        ("pose", "poses (estimate_poses)"),
        ("detect_and_pose", "detection + poses"),
        ("half", "baseline: detection at 640x360"),
        ("no_refine", "baseline: detection, no refinement"),
    ):
        r = s[key]
        print(f"{label:>40} {r['p50_ms']:>8.2f} {r['p90_ms']:>8.2f} {r['p99_ms']:>8.2f} {r['max_ms']:>8.2f}")
    print(
        f"\ndetection p50: {result['ratio_detect_full_over_half_p50']:.2f}x the half-resolution frame's, "
        f"{result['ratio_detect_subpix_over_no_refinement_p50']:.2f}x the unrefined detector's"
    )
    print(
        f"accuracy: at least {acc['objects_with_pose_min']} of {len(poses)} objects posed per frame; "
        f"translation median {acc['translation_mm_median']} mm (max {acc['translation_mm_max']}), "
        f"rotation median {acc['rotation_deg_median']} deg (max {acc['rotation_deg_max']})"
    )
    c = latency["capture_to_scene_ms"]
    print(
        f"camera to scene (a service, a box sliding 2 cm a frame, {latency['updates']} updates): "
        f"p50 {c['p50']:.1f} ms, p99 {c['p99']:.1f} ms"
    )
    write_result(args.out, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
