// Coordinate conversion between WebXR / three.js and the AHEAD protocol's headset world frame.
//
// WebXR (and three.js): right-handed, x right, y up, -z forward, metres.
// Protocol (Unity, docs/protocol.md "Units and frames"): left-handed, x right, y up, +z forward, metres.
//
// The two differ by the mirror M = diag(1, 1, -1) (det -1: a change of handedness, not a rotation).
// Positions and directions: p' = M p = (x, y, -z).
// Orientations: a body's local axes go through the same mirror as the world, R' = M R M, a proper
// rotation again. In quaternion form the vector part is an axial vector and picks up det M = -1:
// (v, w) -> (-M v, w), i.e. (qx, qy, qz, qw) -> (-qx, -qy, qz, qw).
// M is its own inverse, so each conversion is also its own inverse.

/** Unity/protocol position [x, y, z] -> WebXR/three.js position. */
export function unityToXrPosition(p) {
  return [p[0], p[1], -p[2]];
}

/** WebXR/three.js position -> Unity/protocol position. */
export function xrToUnityPosition(p) {
  return [p[0], p[1], -p[2]];
}

/** Unity/protocol quaternion [x, y, z, w] -> WebXR/three.js quaternion [x, y, z, w]. */
export function unityToXrQuaternion(q) {
  return [-q[0], -q[1], q[2], q[3]];
}

/** WebXR/three.js quaternion [x, y, z, w] -> Unity/protocol quaternion [x, y, z, w]. */
export function xrToUnityQuaternion(q) {
  return [-q[0], -q[1], q[2], q[3]];
}

/** A protocol Pose {position, rotation} -> the same pose in the WebXR frame. */
export function unityToXrPose(pose) {
  return { position: unityToXrPosition(pose.position), rotation: unityToXrQuaternion(pose.rotation) };
}

/** A WebXR pose {position, rotation} -> a protocol Pose. */
export function xrToUnityPose(pose) {
  return { position: xrToUnityPosition(pose.position), rotation: xrToUnityQuaternion(pose.rotation) };
}

/** Rotate vector v by unit quaternion q = [x, y, z, w] (Hamilton convention, as three.js and Unity). */
export function rotateVector(q, v) {
  const [x, y, z, w] = q;
  // t = 2 * cross(q.xyz, v); v' = v + w t + cross(q.xyz, t)
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

/** Unit quaternion [x, y, z, w] -> row-major 3x3 rotation matrix. */
export function quatToMatrix(q) {
  const n = Math.hypot(q[0], q[1], q[2], q[3]) || 1;
  const [x, y, z, w] = q.map((c) => c / n);
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}

/** Hamilton product a * b of quaternions [x, y, z, w]. */
export function quatMultiply(a, b) {
  const [ax, ay, az, aw] = a;
  const [bx, by, bz, bw] = b;
  return [
    aw * bx + ax * bw + ay * bz - az * by,
    aw * by - ax * bz + ay * bw + az * bx,
    aw * bz + ax * by - ay * bx + az * bw,
    aw * bw - ax * bx - ay * by - az * bz,
  ];
}

/** The inverse of a unit quaternion. */
export function quatConjugate(q) {
  return [-q[0], -q[1], -q[2], q[3]];
}
