"""`ahead dataset plot`: pictures that let a person judge whether the motion looks human.

One PNG with three panels for a few episodes: the top-down paths over the scene (x right, z forward,
as the operator sees the table), the palm speed over time with the grasp marked, and the head's
angle to the target against the palm's distance to it (the head should turn first).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ahead.core.geometry import FORWARD, rotate
from ahead.data.episode import Episode


def head_angle_to(ep: Episode, target: np.ndarray) -> np.ndarray:
    """Angle (degrees) between the head-forward ray and the direction from the head to ``target``."""
    fwd = rotate(ep.head_rotation, FORWARD)
    to = target - ep.head_position
    to /= np.linalg.norm(to, axis=1, keepdims=True)
    angle: np.ndarray = np.degrees(np.arccos(np.clip(np.sum(fwd * to, axis=1), -1.0, 1.0)))
    return angle


def plot_episodes(episodes: Sequence[Episode], out: Path, title: str = "") -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon

    if not episodes:
        raise ValueError("no episodes to plot")
    # One scene per picture, so the paths are drawn over the objects and slots they happened among.
    first = episodes[0]
    episodes = [
        e for e in episodes if np.array_equal(e.scene.object_descriptors, first.scene.object_descriptors)
    ]
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.2))
    colours = plt.get_cmap("tab10")
    top, speed, lead = axes
    lead2 = lead.twinx()
    lead2.set_ylabel("palm to object (m), dashed")
    scene = episodes[0].scene
    for o in scene.objects:
        corners = o.corners()[:, [0, 2]]
        hull = corners[[0, 1, 5, 4]] if len(corners) == 8 else corners
        top.add_patch(Polygon(hull, closed=True, fill=True, alpha=0.25, color="grey"))
        top.annotate(o.id, o.position[[0, 2]], fontsize=6, ha="center", va="center")
    for s in scene.slots:
        top.add_patch(
            Circle((s.centre[0], s.centre[2]), s.radius, fill=False, ls="--", color="teal", alpha=0.6)
        )
        top.annotate(s.id, (s.centre[0], s.centre[2]), fontsize=6, ha="center", color="teal")
    for k, ep in enumerate(episodes):
        c = colours(k % 10)
        palm = ep.palm
        t = ep.times - ep.info.t_start
        label = f"{ep.participant} {ep.info.object_id}->{ep.info.slot_id}"
        pre = ep.times <= ep.t_grasp
        top.plot(palm[pre, 0], palm[pre, 2], "-", color=c, lw=1.2, label=label)
        top.plot(palm[~pre, 0], palm[~pre, 2], "--", color=c, lw=1.0)
        top.plot(ep.head_position[:, 0], ep.head_position[:, 2], ":", color=c, lw=0.8)
        ok = ep.tracked  # dropouts hold the last pose and then jump: leave them out of the speed
        v = np.linalg.norm(np.gradient(palm[ok], ep.times[ok], axis=0), axis=1)
        v = np.convolve(v, np.ones(5) / 5, mode="same")  # 83 ms smoothing: tracking noise, not motion
        speed.plot(t[ok], v, color=c, lw=1.0)
        speed.axvline(ep.t_grasp - ep.info.t_start, color=c, lw=0.6, ls=":")
        obj = ep.scene.objects[ep.object_index].position
        dist = np.linalg.norm(palm - obj, axis=1)
        lead.plot(t[pre], head_angle_to(ep, obj)[pre], color=c, lw=1.0)
        lead2.plot(t[pre], dist[pre], color=c, lw=0.8, ls="--")
    top.set(
        xlim=(-0.9, 0.9),
        ylim=(-0.75, 0.6),
        aspect="equal",
        xlabel="x (m, right)",
        ylabel="z (m, forward)",
        title="top-down: palm (reach solid, transport dashed), head dotted",
    )
    top.legend(fontsize=6, loc="lower left")
    speed.set(
        xlabel="time from start signal (s)", ylabel="palm speed (m/s)", title="speed profiles (grasp dotted)"
    )
    lead.set(
        xlabel="time from start signal (s)",
        ylabel="head-forward to object angle (deg), solid",
        title="head leads hand: angle falls before the distance does",
    )
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=130)
    plt.close(fig)
    return out
