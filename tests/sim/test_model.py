"""The MuJoCo cell model: DH kinematics exactly, masses, actuator layout, collision filtering, scenery."""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
import pytest

from ahead.motion.ur10e import (
    DH_A,
    DH_ALPHA,
    DH_D,
    GRIPPER_MASS_KG,
    GRIPPER_STROKE_M,
    JOINT_LIMITS_RAD,
    LINK_MASSES_KG,
    TCP_OFFSET_M,
)
from ahead.sim.model import (
    FINGER_JOINTS,
    FLANGE_SITE,
    GRIPPER_ACTUATOR,
    GRIPPER_BODY,
    JOINTS,
    LINK_NAMES,
    PAD_GEOMS,
    TABLE_GEOM,
    TCP_SITE,
    SimObject,
    SimSlot,
    build_model,
    slot_site,
)


def dh_fk(q: np.ndarray, tool: float = 0.0) -> np.ndarray:
    """Standard DH: T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); then ``tool`` along the flange z."""
    t = np.eye(4)
    for qi, d, a, alpha in zip(q, DH_D, DH_A, DH_ALPHA, strict=True):
        ct, st, ca, sa = math.cos(qi), math.sin(qi), math.cos(alpha), math.sin(alpha)
        t = t @ np.array(
            [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]
        )
    offset = np.eye(4)
    offset[2, 3] = tool
    return t @ offset


@pytest.fixture(scope="module")
def model() -> Any:
    return build_model(
        [SimObject("box", (0.6, 0.2, 0.04), (0.05, 0.05, 0.08), yaw=0.3)],
        [SimSlot("s", (0.5, -0.4, 0.1), 0.15)],
    )


def test_tcp_and_flange_match_dh_chain(model: Any) -> None:
    m = model
    d = mujoco.MjData(m)
    rng = np.random.default_rng(7)
    tcp, flange = m.site(TCP_SITE).id, m.site(FLANGE_SITE).id
    qadr = [m.jnt_qposadr[m.joint(j).id] for j in JOINTS]
    for _ in range(100):
        q = rng.uniform(-math.pi, math.pi, 6)
        d.qpos[qadr] = q
        mujoco.mj_kinematics(m, d)
        for site, tool in ((tcp, TCP_OFFSET_M), (flange, 0.0)):
            want = dh_fk(q, tool)
            np.testing.assert_allclose(d.site_xpos[site], want[:3, 3], atol=1e-6)
            np.testing.assert_allclose(d.site_xmat[site].reshape(3, 3), want[:3, :3], atol=1e-6)


def test_masses_ranges_and_options(model: Any) -> None:
    m = model
    for name, mass in zip(LINK_NAMES, LINK_MASSES_KG, strict=True):
        assert m.body(name).mass[0] == pytest.approx(mass, rel=1e-9)
        assert m.body_gravcomp[m.body(name).id] == 1.0
    gripper = m.body(GRIPPER_BODY).id
    assert m.body_subtreemass[gripper] == pytest.approx(GRIPPER_MASS_KG)
    for joint, (lo, hi) in zip(JOINTS, JOINT_LIMITS_RAD, strict=True):
        np.testing.assert_allclose(m.joint(joint).range, [lo, hi])
    for joint in FINGER_JOINTS:
        np.testing.assert_allclose(m.joint(joint).range, [0.0, GRIPPER_STROKE_M / 2])
    assert m.opt.timestep == 0.002
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # ctrl[0:6] joint positions, ctrl[6] gripper width, ctrl[7:13] joint velocities
    assert m.nu == 13
    assert [m.actuator(i).name for i in range(6)] == list(JOINTS)
    assert m.actuator(6).name == GRIPPER_ACTUATOR
    np.testing.assert_allclose(m.actuator(6).ctrlrange, [0.0, GRIPPER_STROKE_M])
    np.testing.assert_allclose(m.actuator(6).forcerange, [-100.0, 100.0])
    assert m.body("box").mass[0] == pytest.approx(400 * 0.05 * 0.05 * 0.08)


def _collide(m: Any, g1: int, g2: int) -> bool:
    return bool(
        (m.geom_contype[g1] & m.geom_conaffinity[g2]) or (m.geom_contype[g2] & m.geom_conaffinity[g1])
    )


def test_collision_filtering(model: Any) -> None:
    m = model
    robot = [g for g in range(m.ngeom) if m.geom(g).name.startswith("robot/")]
    assert not any(_collide(m, a, b) for a in robot for b in robot)
    table, box = m.geom(TABLE_GEOM).id, m.geom("box").id
    fingers = [g for g in robot if "finger" in m.geom(g).name or g in {m.geom(p).id for p in PAD_GEOMS}]
    assert len(fingers) == 4
    assert all(_collide(m, f, table) and _collide(m, f, box) for f in fingers)
    assert all(_collide(m, g, box) for g in robot)  # the arm can knock boxes over
    assert _collide(m, box, table)
    slot_disc = m.geom(slot_site("s")).id
    assert not any(_collide(m, slot_disc, g) for g in range(m.ngeom))


def test_no_self_contacts_in_random_poses() -> None:
    m = build_model()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(3)
    for _ in range(50):
        d.qpos[:6] = rng.uniform(-math.pi, math.pi, 6)
        mujoco.mj_forward(m, d)
        names = {(m.geom(c.geom1).name, m.geom(c.geom2).name) for c in d.contact}
        assert not [p for p in names if p[0].startswith("robot/") and p[1].startswith("robot/")]


def test_objects_and_slots_placed(model: Any) -> None:
    m = model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.body("box").xpos, [0.6, 0.2, 0.04])
    np.testing.assert_allclose(d.body("box").xquat, [math.cos(0.15), 0, 0, math.sin(0.15)], atol=1e-12)
    np.testing.assert_allclose(d.site(slot_site("s")).xpos, [0.5, -0.4, 0.1])
    assert m.geom(slot_site("s")).size[0] == pytest.approx(0.15)
    assert d.ncon == 0 or all(
        m.geom(c.geom1).name == TABLE_GEOM or m.geom(c.geom2).name == TABLE_GEOM for c in d.contact
    )


def test_bad_scenes_rejected() -> None:
    with pytest.raises(ValueError, match="unique"):
        build_model([SimObject("a", (0, 0, 0.1), (0.1, 0.1, 0.1))] * 2)
    with pytest.raises(ValueError, match="clash"):
        build_model([SimObject("robot/x", (0, 0, 0.1), (0.1, 0.1, 0.1))])
    with pytest.raises(ValueError):
        SimObject("a", (0, 0, 0.1), (0.1, -0.1, 0.1))
    with pytest.raises(ValueError):
        SimSlot("s", (0, 0), 0.1)  # type: ignore[arg-type]
