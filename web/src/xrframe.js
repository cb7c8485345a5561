// One WebXR hand + viewer sample -> a protocol `frame` (docs/protocol.md "Hand joints", "Frame").
//
// WebXR's XRHand has 25 joints in OpenXR order without the palm: WebXR index i is OpenXR index i + 1.
// The protocol wants all 26 (palm first) in Unity's frame; the palm is sent by its OpenXR definition,
// the centre of the middle finger's metacarpal (the midpoint of WebXR's middle-finger-metacarpal and
// middle-finger-phalanx-proximal joints), the palm the training data and the service's rules use.
// (The wrist-to-knuckle midpoint sits ~1.8 cm from it, toward the wrist.) Positions and the head pose
// go through the WebXR -> Unity mirror of frames.js. Pure: the XR session code calls it once per frame.

import { xrToUnityPosition, xrToUnityQuaternion } from './frames.js';

export const XR_JOINTS = 25;
export const PROTOCOL_JOINTS = 26;
// WebXR indices (OpenXR index - 1): OpenXR palm 0, wrist 1, thumb 2-5, index 6-10, middle metacarpal 11,
// middle proximal 12
export const MIDDLE_METACARPAL = 10;
export const MIDDLE_PROXIMAL = 11;

/**
 * @param {number} t        headset time, seconds (the XR frame's time / 1000)
 * @param {(number[]|null)[]|null} joints  25 WebXR joint positions [x, y, z] (null: that joint not tracked),
 *                          or null when the hand is not tracked at all
 * @param {{position: number[], orientation: number[]}} viewer  the viewer pose (WebXR frame, [x,y,z,w])
 * @param {number[][]|null} last  the previous frame's 26 protocol joints, held while tracking is lost
 * @returns the frame message as a plain object
 */
export function frameFromXR(t, joints, viewer, last = null) {
  const head = { position: xrToUnityPosition(viewer.position), rotation: xrToUnityQuaternion(viewer.orientation) };
  const hold = last ?? Array.from({ length: PROTOCOL_JOINTS }, () => head.position.slice());
  if (joints === null) {
    return { type: 'frame', t, joints: hold.map((p) => p.slice()), tracked: false, head };
  }
  if (joints.length !== XR_JOINTS) {
    throw new Error(`frameFromXR: ${joints.length} joints; WebXR hands have ${XR_JOINTS}`);
  }
  const out = new Array(PROTOCOL_JOINTS);
  const seen = new Array(PROTOCOL_JOINTS).fill(true);
  joints.forEach((p, i) => {
    if (p === null) {
      out[i + 1] = hold[i + 1].slice();
      seen[i + 1] = false;
    } else {
      out[i + 1] = xrToUnityPosition(p);
    }
  });
  const metacarpal = joints[MIDDLE_METACARPAL];
  const proximal = joints[MIDDLE_PROXIMAL];
  if (metacarpal !== null && proximal !== null) {
    out[0] = xrToUnityPosition([0, 1, 2].map((k) => (metacarpal[k] + proximal[k]) / 2));
  } else {
    out[0] = hold[0].slice();
    seen[0] = false;
  }
  // Without a palm the model has no window to work with: the frame counts as untracked (the server
  // holds), and joint_tracked says which joints were missing.
  const frame = { type: 'frame', t, joints: out, tracked: seen[0], head };
  if (seen.some((s) => !s)) frame.joint_tracked = seen;
  return frame;
}
