//! The palm's path in the pick protocol: a pure translation d(t) of the
//! palm from its pose at the grasp, the sum of two minimum-jerk moves
//! from rest to rest, the approach from the pre-grasp d = r to d = 0 and
//! the lift from 0 to l.
//!
//! A trial simulates it in the frame that moves with the palm (rapier 0.36
//! integrates a multibody twice per step when its root is kinematic, so the
//! palm stays a fixed body): the table moves by −d(t) and gravity becomes
//! g − d̈(t). That frame translates with acceleration d̈(t), so in it every
//! body feels the uniform inertial force −m d̈ on top of m g: the two
//! descriptions are the same motion, exactly, for a palm that does not
//! turn. World positions are the frame's plus d(t).

use hand_control::trajectory::MinimumJerk;
use nalgebra::Vector3;

use crate::error::{control_in, Result, SimError};

/// The palm's translation d(t) from its pose at the grasp (see the module).
#[derive(Debug, Clone, PartialEq)]
pub struct PalmPath {
    approach: MinimumJerk,
    lift: MinimumJerk,
}

impl PalmPath {
    /// From the pre-grasp offset `retreat` to 0 over `approach_duration`
    /// from `approach_start`, then from 0 to `lift` over `lift_duration`
    /// from `lift_start` (times in s, durations > 0, the lift after the
    /// approach).
    pub fn new(
        retreat: &Vector3<f64>,
        approach_start: f64,
        approach_duration: f64,
        lift: &Vector3<f64>,
        lift_start: f64,
        lift_duration: f64,
    ) -> Result<Self> {
        if lift_start < approach_start + approach_duration {
            return Err(SimError::InvalidGrasp {
                what: "palm path".into(),
                reason: format!(
                    "the lift starts at {lift_start} s, before the approach ends at {} s",
                    approach_start + approach_duration
                ),
            });
        }
        let quintic = |from: &Vector3<f64>, to: &Vector3<f64>, t0: f64, duration: f64| {
            MinimumJerk::rest_to_rest(from.as_slice(), to.as_slice(), t0, duration)
                .map_err(control_in("palm path"))
        };
        Ok(Self {
            approach: quintic(
                retreat,
                &Vector3::zeros(),
                approach_start,
                approach_duration,
            )?,
            lift: quintic(&Vector3::zeros(), lift, lift_start, lift_duration)?,
        })
    }

    /// The translation d(t) (m), its velocity ḋ (m/s) and acceleration d̈
    /// (m/s²), without allocating.
    pub fn sample(&self, t: f64) -> Result<[Vector3<f64>; 3]> {
        let mut out = [Vector3::zeros(); 3];
        for path in [&self.approach, &self.lift] {
            let (mut x, mut v, mut a) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            path.sample(t, &mut x, &mut v, &mut a)
                .map_err(control_in("palm path"))?;
            out[0] += Vector3::from(x);
            out[1] += Vector3::from(v);
            out[2] += Vector3::from(a);
        }
        Ok(out)
    }
}
