// UR10e forward kinematics (standard DH) and the placement of the arm in the WebXR frame.
//
// The DH table and the tool offset are copied from ahead/motion/ur10e.py (UR's published table);
// the chain is the one of ahead/motion/kinematics.py dh_fk: base z up, joint i rotates about z_{i-1},
// the flange is frame 6, the TCP is TCP_OFFSET_M along flange z.
import { quatToMatrix } from './frames.js';

export const DH_D = [0.1807, 0.0, 0.0, 0.17415, 0.11985, 0.11655];
export const DH_A = [0.0, -0.6127, -0.57155, 0.0, 0.0, 0.0];
export const DH_ALPHA = [Math.PI / 2, 0.0, 0.0, Math.PI / 2, -Math.PI / 2, 0.0];
export const TCP_OFFSET_M = 0.16;
export const GRIPPER_STROKE_M = 0.085;

// Matrices are row-major 4x4 arrays of arrays.
export function identity4() {
  return [
    [1, 0, 0, 0],
    [0, 1, 0, 0],
    [0, 0, 1, 0],
    [0, 0, 0, 1],
  ];
}

export function mul4(a, b) {
  const out = [[], [], [], []];
  for (let i = 0; i < 4; i++) {
    for (let j = 0; j < 4; j++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[i][k] * b[k][j];
      out[i][j] = s;
    }
  }
  return out;
}

/** Inverse of a rigid transform [R t; 0 1]: [R^T -R^T t; 0 1]. */
export function invRigid(m) {
  const out = identity4();
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) out[i][j] = m[j][i];
    out[i][3] = -(m[0][i] * m[0][3] + m[1][i] * m[1][3] + m[2][i] * m[2][3]);
  }
  return out;
}

function dh(d, a, alpha, theta) {
  const ct = Math.cos(theta), st = Math.sin(theta), ca = Math.cos(alpha), sa = Math.sin(alpha);
  return [
    [ct, -st * ca, st * sa, a * ct],
    [st, ct * ca, -ct * sa, a * st],
    [0, sa, ca, d],
    [0, 0, 0, 1],
  ];
}

/** The frames of the chain in the base frame: [base, frame 1, ..., frame 6 (flange), tcp]. */
export function fkFrames(joints) {
  const frames = [identity4()];
  let t = identity4();
  for (let i = 0; i < 6; i++) {
    t = mul4(t, dh(DH_D[i], DH_A[i], DH_ALPHA[i], joints[i]));
    frames.push(t);
  }
  const tool = identity4();
  tool[2][3] = TCP_OFFSET_M;
  frames.push(mul4(t, tool));
  return frames;
}

/** The TCP pose (4x4) in the base frame. */
export function fk(joints) {
  return fkFrames(joints)[7];
}

// The robot base frame's axes (x forward, y left, z up, right-handed) seen from the WebXR frame with the
// identity calibration: robot x = Unity +z = WebXR -z, robot y = Unity -x = WebXR -x, robot z = up.
// It is M A^T of docs/protocol.md (A the axis change, M the Unity -> WebXR mirror), a proper rotation.
// A body's local axes change the same way, so a TCP orientation R_robot (base frame) reads
// R_xr = R_xr_base R_robot BODY^T in the WebXR frame, with BODY = M A^T.
export const BODY = [
  [0, -1, 0],
  [0, 0, 1],
  [-1, 0, 0],
];

/**
 * The base pose in the WebXR frame (4x4) from the joints and the TCP pose that the robot message gives
 * (already converted to WebXR: {position, rotation}). The client does not know the calibration; the
 * robot message's tcp is FK(joints) mapped through it, so base = tcp_xr * inverse(tcp_base), with the
 * body-axis change BODY between the robot's TCP axes and their WebXR reading.
 */
export function basePoseFromTcp(joints, tcpXr) {
  const tb = fk(joints);
  const rx = quatToMatrix(tcpXr.rotation);
  // R_base = R_xr BODY R_fk^T
  const rxb = [[], [], []];
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) {
    let s = 0;
    for (let k = 0; k < 3; k++) s += rx[i][k] * BODY[k][j];
    rxb[i][j] = s;
  }
  const out = identity4();
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) {
    let s = 0;
    for (let k = 0; k < 3; k++) s += rxb[i][k] * tb[j][k];
    out[i][j] = s;
  }
  for (let i = 0; i < 3; i++) {
    out[i][3] = tcpXr.position[i] - (out[i][0] * tb[0][3] + out[i][1] * tb[1][3] + out[i][2] * tb[2][3]);
  }
  return out;
}
