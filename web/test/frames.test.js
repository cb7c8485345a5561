// node --test web/test/  (pure functions; no browser, no three.js)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import {
  unityToXrPosition, xrToUnityPosition, unityToXrQuaternion, xrToUnityQuaternion,
  unityToXrPose, xrToUnityPose, rotateVector, quatToMatrix,
} from '../src/frames.js';
import { fk, basePoseFromTcp, TCP_OFFSET_M } from '../src/kinematics.js';

const close = (a, b, eps = 1e-9, msg = '') => {
  assert.equal(a.length, b.length, msg);
  a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) <= eps, `${msg} [${i}] ${x} != ${b[i]} (${a} vs ${b})`));
};
const s = Math.SQRT1_2;

test('positions: z flips, x and y stay', () => {
  close(unityToXrPosition([0.1, 0.2, 0.3]), [0.1, 0.2, -0.3]);
  close(xrToUnityPosition([0.1, 0.2, -0.3]), [0.1, 0.2, 0.3]);
});

test('a point forward of the viewer in WebXR (-z) is +z in Unity', () => {
  close(xrToUnityPosition([0, 1.6, -1]), [0, 1.6, 1]);
  // and forward of a rotated viewer: head-forward is the head rotation applied to forward in both frames
  const headXr = [0, Math.sin(Math.PI / 8), 0, Math.cos(Math.PI / 8)]; // 45 deg about y
  const fwdXr = rotateVector(headXr, [0, 0, -1]);
  const fwdUnity = rotateVector(xrToUnityQuaternion(headXr), [0, 0, 1]);
  close(xrToUnityPosition(fwdXr), fwdUnity, 1e-12);
});

test('quaternions: (qx, qy, qz, qw) -> (-qx, -qy, qz, qw)', () => {
  close(unityToXrQuaternion([0.1, 0.2, 0.3, 0.9]), [-0.1, -0.2, 0.3, 0.9]);
  close(xrToUnityQuaternion([0.1, 0.2, 0.3, 0.9]), [-0.1, -0.2, 0.3, 0.9]);
});

test('round trip is the identity', () => {
  const pose = { position: [0.12, -0.4, 2.5], rotation: [0.182574, 0.365148, 0.547723, 0.730297] };
  const back = xrToUnityPose(unityToXrPose(pose));
  close(back.position, pose.position);
  close(back.rotation, pose.rotation);
  const xr = { position: [-1, 0.5, -0.25], rotation: [-0.5, 0.5, 0.5, 0.5] };
  const again = unityToXrPose(xrToUnityPose(xr));
  close(again.position, xr.position);
  close(again.rotation, xr.rotation);
});

test('a rotation of 90 deg about y maps to -90 deg about y', () => {
  // Unity: +90 deg about y (left-handed, clockwise seen from above) takes forward +z to right +x.
  const qu = [0, s, 0, s];
  close(rotateVector(qu, [0, 0, 1]), [1, 0, 0], 1e-12, 'unity: forward -> right');
  const qx = unityToXrQuaternion(qu);
  close(qx, [0, -s, 0, s], 1e-12);
  // WebXR: the same physical turn takes forward (-z) to right (+x): -90 deg about y, right-handed.
  close(rotateVector(qx, [0, 0, -1]), [1, 0, 0], 1e-12, 'xr: forward -> right');
});

test('any rotation: R_xr = M R_unity M, so rotating a converted vector commutes', () => {
  const qu = [0.3, -0.5, 0.4, 0.7];
  const n = Math.hypot(...qu);
  const q = qu.map((c) => c / n);
  for (const v of [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.3, -0.2, 0.9]]) {
    close(unityToXrPosition(rotateVector(q, v)), rotateVector(unityToXrQuaternion(q), unityToXrPosition(v)), 1e-12);
  }
  const m = quatToMatrix(q);
  const det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
    + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  assert.ok(Math.abs(det - 1) < 1e-12);
});

// Generated with the Python side (ahead.motion.kinematics.dh_fk and ahead.core.frames.Calibration with the
// default config's calibration): the joints, the base-frame TCP and the robot message's tcp pose.
const fixture = JSON.parse(readFileSync(new URL('./fixtures/ur10e_calibrated.json', import.meta.url)));

test('UR10e FK matches the Python DH chain', () => {
  for (const p of fixture.poses) close(fk(p.joints).slice(0, 3).map((r) => r[3]), p.tcp_base, 1e-6);
  // HOME_Q: tool down, TCP_OFFSET_M below the flange
  const t = fk(fixture.poses[0].joints);
  close([t[0][2], t[1][2], t[2][2]], [0, 0, -1], 1e-9);
  assert.equal(TCP_OFFSET_M, 0.16);
});

test('the base pose recovered from joints + tcp is the calibrated one, for any arm pose', () => {
  const origin = unityToXrPosition(fixture.base_origin_unity);
  const up = unityToXrPosition(fixture.base_z_unity);
  const fwd = unityToXrPosition(fixture.base_x_unity);
  for (const p of fixture.poses) {
    const b = basePoseFromTcp(p.joints, unityToXrPose(p.tcp));
    close([b[0][3], b[1][3], b[2][3]], origin, 1e-6, 'base origin');
    close([b[0][2], b[1][2], b[2][2]], up, 1e-6, 'base z');
    close([b[0][0], b[1][0], b[2][0]], fwd, 1e-6, 'base x');
  }
});
