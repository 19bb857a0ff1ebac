//! A plan as the grasp protocol's start: the object's pose in the palm
//! frame is the inverse of the planned palm pose, the hand starts with the
//! pre-shape's flexion coordinates [`START_OPENING`] open of the planned
//! contact posture (not beyond the pre-shape) and the controller drives
//! them to `squeeze` beyond it (towards their closed limits, not past
//! them), so that the fingers press on the object where the plan touches
//! it; the other coordinates hold their pre-shape values. A start that
//! overlaps the hand is cleared along the palm normal (the protocol's
//! clearing shift, [`GraspPlacement::clear_side`]).

use hand_kinematics::Model;

use crate::error::Result;
use crate::grasp::{GraspConfig, GraspPlacement};
use crate::grasp_trial::ready_made_gains;
use crate::object::SimObject;
use crate::plan::hand_frame::HandFrame;
use crate::plan::{plan_grasps, GraspPlan, PlanOptions};

/// The default overshoot (rad, or m for a prismatic coordinate) of the
/// closed posture beyond the planned contact posture.
pub const DEFAULT_SQUEEZE: f64 = 0.3;
/// How far (rad, or m) open of the planned contact posture the fingers
/// start.
pub const START_OPENING: f64 = 0.15;

impl GraspPlan {
    /// The protocol's placement of `object` in `model` from this plan (see
    /// the module), with the closed posture `squeeze` beyond the contact
    /// posture.
    pub fn placement(
        &self,
        model: &Model,
        object: &SimObject,
        squeeze: f64,
    ) -> Result<GraspPlacement> {
        let hand = HandFrame::new(model, object)?;
        let mut placement = hand.placement.clone();
        placement.open = self.open.clone();
        placement.closed = self.open.clone();
        let fingers: Vec<usize> = self
            .fingers
            .iter()
            .filter_map(|name| model.fingers().iter().position(|f| &f.name == name))
            .collect();
        for &f in &fingers {
            for &c in &model.fingers()[f].coordinates {
                let sign = hand.closing[c];
                if sign == 0.0 {
                    continue;
                }
                let start = self.q[c] - sign * START_OPENING;
                placement.open[c] = if sign > 0.0 {
                    start.max(self.open[c])
                } else {
                    start.min(self.open[c])
                };
                let pressed = self.q[c] + sign * squeeze;
                placement.closed[c] = if sign > 0.0 {
                    pressed.min(hand.closed[c])
                } else {
                    pressed.max(hand.closed[c])
                };
            }
        }
        placement.object_pose = self.palm_pose.inverse();
        // A start that overlaps the hand (a bench's jitter turning the object
        // into the palm) backs the object away from the palm.
        placement.clear_side = hand.normal;
        Ok(placement)
    }

    /// The squeeze (rad, or m) of the protocol's placement of this plan for
    /// the ready-made law of `config`, a torque: δ = [`DEFAULT_SQUEEZE`] ·
    /// K_p / K_p,law, where K_p is the configured stiffness and K_p,law the
    /// one the law runs with once halved for a stable step, so that each
    /// flexion coordinate presses with K_p,law δ = K_p · [`DEFAULT_SQUEEZE`]
    /// (up to its closed limit) whatever the halving.
    pub fn protocol_squeeze(
        &self,
        model: &Model,
        object: &SimObject,
        config: &GraspConfig,
    ) -> Result<f64> {
        let placement = self.placement(model, object, DEFAULT_SQUEEZE)?;
        let (stiffness, _) = ready_made_gains(model, &placement, config)?;
        Ok(DEFAULT_SQUEEZE * (config.stiffness / stiffness).max(1.0))
    }

    /// The protocol's placement of this plan for the ready-made law of
    /// `config`, squeezing by [`GraspPlan::protocol_squeeze`].
    pub fn protocol_placement(
        &self,
        model: &Model,
        object: &SimObject,
        config: &GraspConfig,
    ) -> Result<GraspPlacement> {
        let squeeze = self.protocol_squeeze(model, object, config)?;
        self.placement(model, object, squeeze)
    }
}

/// The protocol's placement of `object` from the best plan of
/// [`plan_grasps`] (squeeze [`DEFAULT_SQUEEZE`]), and that plan;
/// [`SimError::NoGrasp`](crate::SimError::NoGrasp) when there is none.
pub fn planned_placement(
    model: &Model,
    object: &SimObject,
    options: &PlanOptions,
) -> Result<(GraspPlacement, GraspPlan)> {
    let mut plans = plan_grasps(model, object, options)?;
    let best = plans.plans.swap_remove(0);
    Ok((best.placement(model, object, DEFAULT_SQUEEZE)?, best))
}
