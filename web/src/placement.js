// Where the protocol's world (the table) sits in the XR reference space: a yaw and a translation.
//
// The twin draws the protocol world in three.js's frame (frames.js: the Unity world mirrored in z),
// under one group whose matrix is this placement. A point p in that frame is at R(yaw) p + origin in
// the XR reference space ('local-floor'), and an XR point goes back with R(yaw)^T (p - origin).
// The protocol world puts the table top at y = 0, its near edge at Unity z = NEAR_EDGE_Z, and a seated
// operator's eyes about 0.47 m above it at z = -0.65 (docs/protocol.md "Units and frames",
// ahead/synth/participants.py), facing +z (three.js -z).
import { quatConjugate, quatMultiply, rotateVector } from './frames.js';

export const NEAR_EDGE_Z = -0.45; // Unity z of the table's near edge (the tabletop layouts start at -0.35)
export const EYES = [0, 0.47, -0.65]; // Unity position of a seated operator's eyes

/** The yaw (about +y) that turns three.js forward (-z) into the viewer's horizontal forward. */
export function viewerYaw(orientation) {
  const f = rotateVector(orientation, [0, 0, -1]);
  if (Math.hypot(f[0], f[2]) < 1e-6) return 0; // looking straight down or up: keep facing -z
  return Math.atan2(-f[0], -f[2]);
}

function yawQuat(yaw) {
  return [0, Math.sin(yaw / 2), 0, Math.cos(yaw / 2)];
}

function make(yaw, anchorXr, anchorUnity) {
  const q = yawQuat(yaw);
  const local = rotateVector(q, [anchorUnity[0], anchorUnity[1], -anchorUnity[2]]);
  return { yaw, quaternion: q, origin: [0, 1, 2].map((k) => anchorXr[k] - local[k]) };
}

/** Before the operator places the table: the world in front of the viewer, their eyes at EYES. */
export function placementFromViewer(viewer) {
  return make(viewerYaw(viewer.orientation), viewer.position, EYES);
}

/**
 * The operator pinched on the real table's near edge, at `point` (XR): the table top is at that height,
 * its near edge's centre there, and the world faces where the viewer faces.
 */
export function placementFromEdge(point, viewerOrientation) {
  return make(viewerYaw(viewerOrientation), point, [0, 0, NEAR_EDGE_Z]);
}

/** An XR reference-space point -> the twin's world frame (three.js axes; frames.js mirrors to Unity). */
export function toWorld(placement, p) {
  const d = [p[0] - placement.origin[0], p[1] - placement.origin[1], p[2] - placement.origin[2]];
  return rotateVector(quatConjugate(placement.quaternion), d);
}

/** An XR orientation -> the twin's world frame. */
export function toWorldQuaternion(placement, q) {
  return quatMultiply(quatConjugate(placement.quaternion), q);
}

/** The twin world frame -> XR reference space (the inverse of toWorld). */
export function toXr(placement, p) {
  const r = rotateVector(placement.quaternion, p);
  return [r[0] + placement.origin[0], r[1] + placement.origin[1], r[2] + placement.origin[2]];
}
