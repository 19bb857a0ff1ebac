//! What the contact tests share.

use hand_kinematics::Model;
use hand_sim::{probe_hand, Probe};
use nalgebra::Vector3;

/// Radius of the pinch fingertips (m).
pub const TIP_RADIUS: f64 = 0.008;

/// Two 20 g probe fingertips on ±x, `reach` (m) from the origin, each
/// moving towards it along x (travel ±0.1 m).
pub fn pinch_hand(reach: f64) -> Model {
    let probes = [
        Probe {
            start: Vector3::new(-reach, 0.0, 0.0),
            direction: Vector3::x(),
        },
        Probe {
            start: Vector3::new(reach, 0.0, 0.0),
            direction: -Vector3::x(),
        },
    ];
    probe_hand("pinch", &probes, TIP_RADIUS, 0.02, 0.1).unwrap()
}
