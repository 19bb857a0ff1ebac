//! A two-fingertip pinch by inverse kinematics ([`pinch_posture`]).

use nalgebra::Vector3;

use crate::error::{KinematicsError, Result};
use crate::{forward_kinematics, Data, IkOptions, IkSolver, IkTarget, Model, Shape};

/// The most rounds of [`pinch_posture`].
pub const PINCH_ROUNDS: usize = 30;

/// A pinch posture and how it was reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Pinch {
    /// The posture (nq values).
    pub q: Vec<f64>,
    /// Rounds that improved the gap.
    pub rounds: usize,
    /// IK iterations over all rounds.
    pub iterations: usize,
    /// Reached tip-to-tip distance ‖p_a − p_b‖ (m).
    pub gap: f64,
    /// Wanted tip-to-tip distance g (m).
    pub wanted: f64,
}

/// Radius of the capsule or sphere on the body that carries frame `frame`
/// (0 when that body has none).
fn tip_radius(model: &Model, frame: usize) -> f64 {
    let body = model.frames()[frame].parent;
    model
        .geometries()
        .iter()
        .filter(|g| g.parent == body)
        .filter_map(|g| match g.shape {
            Shape::Capsule { radius, .. } | Shape::Sphere { radius } => Some(radius),
            _ => None,
        })
        .fold(0.0, f64::max)
}

/// The tip frame of finger `name`.
fn tip_frame(model: &Model, name: &str) -> Result<usize> {
    model
        .fingers()
        .iter()
        .find(|f| f.name == name)
        .map(|f| f.tip_frame)
        .ok_or_else(|| {
            KinematicsError::Input(hand_check::invalid(
                "finger",
                format!("model has no `{name}` finger"),
            ))
        })
}

/// A pinch of fingers `a` and `b`: from the posture `start` their
/// fingertips are brought to the distance g = r_a + r_b + `clearance`
/// (r the radius of the capsule or sphere on each tip's link, so the link
/// surfaces end `clearance` apart). Each round takes the midpoint
/// m = (p_a + p_b)/2 and the direction u = (p_a − p_b)/‖p_a − p_b‖ of the
/// current tips and solves damped-least-squares IK for p_a → m + (g/2) u
/// and p_b → m − (g/2) u (the other fingers keep their posture), keeping
/// the best posture by |‖p_a − p_b‖ − g| until a round stops improving it
/// (at most [`PINCH_ROUNDS`]).
pub fn pinch_posture(
    model: &Model,
    start: &[f64],
    (a, b): (&str, &str),
    clearance: f64,
) -> Result<Pinch> {
    let (tip_a, tip_b) = (tip_frame(model, a)?, tip_frame(model, b)?);
    hand_check::check_finite_value("clearance", clearance)?;
    let wanted = tip_radius(model, tip_a) + tip_radius(model, tip_b) + clearance;
    let mut solver = IkSolver::new(model, 2);
    let mut data = Data::new(model);
    let tips_at = |data: &mut Data, q: &[f64]| -> Result<(Vector3<f64>, Vector3<f64>)> {
        forward_kinematics(model, data, q)?;
        Ok((
            data.frame_poses[tip_a].translation.vector,
            data.frame_poses[tip_b].translation.vector,
        ))
    };
    let (pa, pb) = tips_at(&mut data, start)?;
    let mut best = Pinch {
        q: start.to_vec(),
        rounds: 0,
        iterations: 0,
        gap: (pa - pb).norm(),
        wanted,
    };
    let mut q = start.to_vec();
    for round in 1..=PINCH_ROUNDS {
        let (pa, pb) = tips_at(&mut data, &q)?;
        let middle = 0.5 * (pa + pb);
        let u = (pa - pb).try_normalize(1e-12).unwrap_or_else(Vector3::x);
        let targets = [
            IkTarget::position(tip_a, middle + 0.5 * wanted * u),
            IkTarget::position(tip_b, middle - 0.5 * wanted * u),
        ];
        let report = solver.solve(model, &mut data, &targets, &mut q, &IkOptions::default())?;
        let (pa, pb) = tips_at(&mut data, &q)?;
        let gap = (pa - pb).norm();
        best.iterations += report.iterations;
        if (gap - wanted).abs() >= (best.gap - wanted).abs() - 1e-7 {
            break;
        }
        best.q.copy_from_slice(&q);
        best.rounds = round;
        best.gap = gap;
    }
    Ok(best)
}
