// node --test web/test/  -- the WebXR hand -> protocol frame conversion
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { frameFromXR, XR_JOINTS, PROTOCOL_JOINTS } from '../src/xrframe.js';

const hand = () => Array.from({ length: XR_JOINTS }, (_, i) => [0.01 * i, 1.0 + 0.001 * i, -0.4 - 0.002 * i]);
const viewer = { position: [0, 1.6, 0], orientation: [0, 0, 0, 1] };

test('26 joints: WebXR joint i is protocol joint i + 1, mirrored into Unity', () => {
  const xr = hand();
  const f = frameFromXR(12.5, xr, viewer);
  assert.equal(f.type, 'frame');
  assert.equal(f.t, 12.5);
  assert.equal(f.joints.length, PROTOCOL_JOINTS);
  xr.forEach((p, i) => assert.deepEqual(f.joints[i + 1], [p[0], p[1], -p[2]]));
  assert.equal(f.tracked, true);
  assert.equal(f.joint_tracked, undefined);
});

test('the palm is OpenXR\'s: the centre of the middle metacarpal (its two WebXR joints)', () => {
  const xr = hand();
  const f = frameFromXR(1, xr, viewer);
  const want = [0, 1, 2].map((k) => (xr[10][k] + xr[11][k]) / 2);
  assert.deepEqual(f.joints[0], [want[0], want[1], -want[2]]);
  // and protocol joint 12 (OpenXR middle proximal) is WebXR joint 11
  assert.deepEqual(f.joints[12], [xr[11][0], xr[11][1], -xr[11][2]]);
});

test('the head pose goes through the same mirror', () => {
  const s = Math.sin(Math.PI / 8), c = Math.cos(Math.PI / 8);
  const f = frameFromXR(1, hand(), { position: [0.1, 1.6, -0.2], orientation: [0, s, 0, c] });
  assert.deepEqual(f.head.position, [0.1, 1.6, 0.2]);
  assert.deepEqual(f.head.rotation, [-0, -s, 0, c]);
});

test('tracking lost: tracked false, the last joints held', () => {
  const first = frameFromXR(1, hand(), viewer);
  const lost = frameFromXR(1.02, null, viewer, first.joints);
  assert.equal(lost.tracked, false);
  assert.deepEqual(lost.joints, first.joints);
  const partial = hand();
  partial[11] = null; // the middle proximal is lost: so is the palm
  const f = frameFromXR(1.04, partial, viewer, first.joints);
  assert.equal(f.tracked, false);
  assert.equal(f.joint_tracked[0], false);
  assert.equal(f.joint_tracked[12], false);
  assert.equal(f.joint_tracked.filter((x) => !x).length, 2);
  assert.deepEqual(f.joints[12], first.joints[12]);
  const noWrist = hand();
  noWrist[0] = null; // the wrist alone: the palm (the metacarpal's centre) is still there
  const g = frameFromXR(1.06, noWrist, viewer, first.joints);
  assert.equal(g.tracked, true);
  assert.equal(g.joint_tracked[1], false);
});

test('a hand with the wrong joint count is refused', () => {
  assert.throws(() => frameFromXR(1, hand().slice(1), viewer), /24 joints; WebXR hands have 25/);
});
