import assert from 'node:assert/strict';
import { test } from 'node:test';
import { bodyPoses, chainTo, compose, framePoses, IDENTITY, motion } from '#kinematics';

// A planar 2R arm in the x-y plane: links of 0.3 and 0.2 m along x, both joints about z.
const arm = {
  bodies: ['base', 'upper', 'fore'],
  joints: [
    { parent: 0, placement: [...IDENTITY], kind: 'revolute', axis: [0, 0, 1], coordinate: 0, ratio: 1, offset: 0 },
    { parent: 1, placement: [1, 0, 0, 0.3, 0, 1, 0, 0, 0, 0, 1, 0], kind: 'revolute', axis: [0, 0, 1], coordinate: 1, ratio: 2, offset: 0.1 },
  ],
  frames: [{ name: 'tip', body: 2, placement: [1, 0, 0, 0.2, 0, 1, 0, 0, 0, 0, 1, 0], kind: 'fingertip' }],
};

test('the tip of a 2R arm is at l1 (cos q1, sin q1) + l2 (cos θ, sin θ), θ = q1 + 2 q2 + 0.1', () => {
  const q = [0.7, -0.4];
  const tip = framePoses(arm, bodyPoses(arm, q))[0];
  const theta = q[0] + 2 * q[1] + 0.1;
  assert.ok(Math.abs(tip[3] - (0.3 * Math.cos(q[0]) + 0.2 * Math.cos(theta))) < 1e-15);
  assert.ok(Math.abs(tip[7] - (0.3 * Math.sin(q[0]) + 0.2 * Math.sin(theta))) < 1e-15);
  assert.ok(Math.abs(tip[0] - Math.cos(theta)) < 1e-15);
  assert.equal(tip[11], 0);
});

test('a turn about a skew axis is a rotation that keeps the axis', () => {
  const axis = [1 / 3, 2 / 3, 2 / 3];
  const r = motion('revolute', axis, 1.1);
  const rt = compose(r, [r[0], r[4], r[8], 0, r[1], r[5], r[9], 0, r[2], r[6], r[10], 0]);
  rt.forEach((v, k) => assert.ok(Math.abs(v - IDENTITY[k]) < 1e-15, `R Rᵀ entry ${k}`));
  const turned = [0, 1, 2].map((i) => r[4 * i] * axis[0] + r[4 * i + 1] * axis[1] + r[4 * i + 2] * axis[2]);
  turned.forEach((v, i) => assert.ok(Math.abs(v - axis[i]) < 1e-15));
  assert.deepEqual(motion('prismatic', [0, 0, 1], 0.25), [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.25]);
});

test('the chain to a body runs from the base', () => {
  assert.deepEqual(chainTo(arm, 2), [0, 1, 2]);
  assert.deepEqual(chainTo(arm, 0), [0]);
});
