//! Closing fingers onto the object, GraspIt's auto-grasp rule: each
//! finger's flexion coordinates advance together towards their closed
//! limits; when a link touches the object (parry distance d ≤ the touch
//! distance), the coordinates that move that link stop, and the ones
//! distal to it go on, until every coordinate has stopped or reached its
//! limit. An opposing finger closes in two stages: first the coordinates
//! that turn it towards the palm, then those that curl it towards the
//! fingers ([`HandFrame::curls`]).
//!
//! A step never tunnels through the object: with the shapes' distance d
//! and a bound L_c on the speed of their points per unit of coordinate c
//! (m/rad: |ratio| · the longest reach from the joint through the chain,
//! posture-independent), a common step s of every moving coordinate moves
//! no point by more than s Σ_c L_c, so the step s = d / Σ_c L_c keeps d ≥ 0
//! (conservative advancement). Steps are at least [`MIN_STEP`], and a step
//! that overlaps the object is bisected back to contact.

use hand_kinematics::{forward_kinematics, Data, JointKind, Model};

use crate::error::kinematics;
use crate::error::Result;
use crate::plan::hand_frame::HandFrame;
use crate::plan::scene::PlanScene;

/// Smallest common step of the closing coordinates (rad, or m).
pub(crate) const MIN_STEP: f64 = 0.01;
/// Largest common step (rad, or m).
const MAX_STEP: f64 = 0.2;
/// Bisections of a step that overlaps the object.
const BISECTIONS: usize = 12;

/// The closing of fingers onto an object, with its buffers.
#[derive(Debug, Clone)]
pub(crate) struct Closer {
    data: Data,
    /// Per coordinate: the link shapes it moves.
    moved: Vec<Vec<usize>>,
    /// Per coordinate: the speed bound L_c of the points it moves.
    lever: Vec<f64>,
    /// Scratch: moving coordinates, the shapes they move, a trial posture.
    moving: Vec<usize>,
    shapes: Vec<usize>,
    trial: Vec<f64>,
}

impl Closer {
    /// The moved shapes and speed bounds of `model`'s coordinates.
    pub fn new(model: &Model, scene: &PlanScene) -> Self {
        let nq = model.nq();
        let mut moved = vec![Vec::new(); nq];
        let mut lever = vec![0.0; nq];
        for (s, shape) in scene.links.iter().enumerate() {
            let Some(body) = shape.parent else { continue };
            let own = shape.bound_centre.norm() + shape.bound_radius;
            for c in 0..nq {
                let mut speed = 0.0;
                let mut moves = false;
                for (j, joint) in model.joints().iter().enumerate() {
                    if joint.coupling.coordinate != c || !model.is_ancestor(j, body) {
                        continue;
                    }
                    moves = true;
                    let reach = match joint.kind {
                        JointKind::Prismatic => 1.0,
                        JointKind::Revolute => chain_reach(model, j, body) + own,
                    };
                    speed += joint.coupling.ratio.abs() * reach;
                }
                if moves {
                    moved[c].push(s);
                    lever[c] = f64::max(lever[c], speed);
                }
            }
        }
        Self {
            data: Data::new(model),
            moved,
            lever,
            moving: Vec::with_capacity(nq),
            shapes: Vec::with_capacity(scene.links.len()),
            trial: vec![0.0; nq],
        }
    }

    /// The body poses of the last evaluated posture.
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// Closes the flexion coordinates of `fingers` from `q` (in: the
    /// pre-shape, which must not overlap the object; out: the closed
    /// posture), stopping the links that come within `touch` (m) of the
    /// object in `scene`.
    pub fn close(
        &mut self,
        model: &Model,
        scene: &mut PlanScene,
        hand: &HandFrame,
        fingers: &[usize],
        touch: f64,
        q: &mut [f64],
    ) -> Result<()> {
        for &f in fingers {
            for curling in [false, true] {
                self.moving.clear();
                for &c in &model.fingers()[f].coordinates {
                    if hand.closing[c] != 0.0
                        && hand.curls[c] == curling
                        && !self.moving.contains(&c)
                        && q[c] != hand.closed[c]
                    {
                        self.moving.push(c);
                    }
                }
                self.close_finger(model, scene, hand, touch, q)?;
            }
        }
        Ok(())
    }

    /// Advances `self.moving` until each has stopped (see the module).
    fn close_finger(
        &mut self,
        model: &Model,
        scene: &mut PlanScene,
        hand: &HandFrame,
        touch: f64,
        q: &mut [f64],
    ) -> Result<()> {
        let mut trial = std::mem::take(&mut self.trial);
        let result = self.advance(model, scene, hand, touch, q, &mut trial);
        self.trial = trial;
        result
    }

    /// The loop of [`Closer::close_finger`] with the trial posture buffer.
    fn advance(
        &mut self,
        model: &Model,
        scene: &mut PlanScene,
        hand: &HandFrame,
        touch: f64,
        q: &mut [f64],
        trial: &mut [f64],
    ) -> Result<()> {
        let mut distance = self.evaluate(model, scene, q)?;
        while !self.moving.is_empty() {
            if distance <= touch {
                self.stop_within(scene, distance.max(touch));
                distance = self.evaluate(model, scene, q)?;
                continue;
            }
            let lever: f64 = self.moving.iter().map(|&c| self.lever[c]).sum();
            let step = (distance / lever.max(1e-9)).clamp(MIN_STEP, MAX_STEP);
            self.step_into(q, hand, step, trial);
            let reached = self.evaluate(model, scene, trial)?;
            if reached > 0.0 {
                q.copy_from_slice(trial);
                distance = reached;
                self.stop_at_limits(q, hand);
                continue;
            }
            // The step overlaps the object: bisect back to the longest
            // step that keeps it clear.
            let (mut lo, mut hi) = (0.0, step);
            for _ in 0..BISECTIONS {
                let mid = 0.5 * (lo + hi);
                self.step_into(q, hand, mid, trial);
                let d = self.evaluate(model, scene, trial)?;
                if d > 0.0 {
                    lo = mid;
                    if d <= touch {
                        break;
                    }
                } else {
                    hi = mid;
                }
            }
            self.step_into(q, hand, lo, trial);
            q.copy_from_slice(trial);
            distance = self.evaluate(model, scene, q)?;
            // In contact within the bisection's resolution: the nearest
            // shapes stop.
            self.stop_within(scene, distance.max(touch));
            distance = self.evaluate(model, scene, q)?;
            self.stop_at_limits(q, hand);
        }
        self.evaluate(model, scene, q)?;
        Ok(())
    }

    /// `trial` = `q` with every moving coordinate advanced by `step`
    /// towards its closed value (not beyond it).
    fn step_into(&self, q: &[f64], hand: &HandFrame, step: f64, trial: &mut [f64]) {
        trial.copy_from_slice(q);
        for &c in &self.moving {
            let next = q[c] + hand.closing[c] * step;
            trial[c] = if hand.closing[c] > 0.0 {
                next.min(hand.closed[c])
            } else {
                next.max(hand.closed[c])
            };
        }
    }

    /// Forward kinematics at `q` and the smallest distance to the object of
    /// the shapes the moving coordinates move (+∞ without any).
    fn evaluate(&mut self, model: &Model, scene: &mut PlanScene, q: &[f64]) -> Result<f64> {
        forward_kinematics(model, &mut self.data, q).map_err(|e| kinematics(model, e))?;
        self.shapes.clear();
        for &c in &self.moving {
            for &s in &self.moved[c] {
                if !self.shapes.contains(&s) {
                    self.shapes.push(s);
                }
            }
        }
        let mut nearest = f64::INFINITY;
        for &s in &self.shapes {
            scene.update_link(&self.data, s);
            nearest = nearest.min(scene.distance(s));
        }
        Ok(nearest)
    }

    /// Stops the moving coordinates that move a shape within `within` (m)
    /// of the object (poses of the last evaluation).
    fn stop_within(&mut self, scene: &PlanScene, within: f64) {
        let moved = &self.moved;
        self.moving
            .retain(|&c| !moved[c].iter().any(|&s| scene.distance(s) <= within));
    }

    /// Drops the coordinates that have reached their closed value.
    fn stop_at_limits(&mut self, q: &[f64], hand: &HandFrame) {
        self.moving.retain(|&c| q[c] != hand.closed[c]);
    }
}

/// An upper bound on the distance from joint `joint`'s origin to body
/// `body`'s origin over every posture: the sum of the joint placements'
/// offsets along the chain between them.
fn chain_reach(model: &Model, joint: usize, body: usize) -> f64 {
    let mut reach = 0.0;
    let mut cursor = body;
    while cursor != joint {
        reach += model.joints()[cursor].placement.translation.vector.norm();
        match model.joints()[cursor].parent {
            Some(p) => cursor = p,
            None => break,
        }
    }
    reach
}
