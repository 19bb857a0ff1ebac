// Rigid poses as 12 numbers [R p] (row-major 3 × 4, metres) and the forward
// kinematics of an exported tree (hand_view::KinematicTree):
// ⁰T_body = ⁰T_parent · placement · motion(ratio · q_c + offset) and
// ⁰T_frame = ⁰T_body · placement, the formulas of
// hand_kinematics::forward_kinematics.

/** The identity pose. */
export const IDENTITY = Object.freeze([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]);

/** a · b for poses a, b. */
export function compose(a, b) {
  const out = new Array(12);
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 4; j++) {
      let v = j === 3 ? a[4 * i + 3] : 0;
      for (let k = 0; k < 3; k++) {
        v += a[4 * i + k] * b[4 * k + j];
      }
      out[4 * i + j] = v;
    }
  }
  return out;
}

/** The pose of joint motion(θ): a turn about the unit axis, or a shift along it. */
export function motion(kind, axis, theta) {
  const [x, y, z] = axis;
  if (kind === 'prismatic') {
    return [1, 0, 0, x * theta, 0, 1, 0, y * theta, 0, 0, 1, z * theta];
  }
  const c = Math.cos(theta);
  const s = Math.sin(theta);
  const t = 1 - c;
  return [
    t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0,
    t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0,
    t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0,
  ];
}

/** World pose of every body (base first) at posture q. */
export function bodyPoses(tree, q) {
  const poses = [IDENTITY];
  for (const joint of tree.joints) {
    const theta = joint.ratio * q[joint.coordinate] + joint.offset;
    const local = compose(joint.placement, motion(joint.kind, joint.axis, theta));
    poses.push(compose(poses[joint.parent], local));
  }
  return poses;
}

/** World pose of every named frame, given the body poses. */
export function framePoses(tree, bodies) {
  return tree.frames.map((frame) => compose(bodies[frame.body], frame.placement));
}

/** The bodies from the base to `body` (inclusive), base first. */
export function chainTo(tree, body) {
  const chain = [];
  for (let b = body; b > 0; b = tree.joints[b - 1].parent) {
    chain.unshift(b);
  }
  chain.unshift(0);
  return chain;
}
