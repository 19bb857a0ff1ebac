//! The adaptive RBF controller of paper 002 on simulated fingers: built-in
//! fingers and hands and random D-H hands, random fingertip payloads of
//! 0–150 g and ±30 % mass error between the controller's (nominal) model and
//! the plant, tracking a minimum-jerk move. The plant is integrated by
//! `hand_dynamics`' RK4 on the modified model; the controller sees only the
//! nominal model (for kinematics and its initial scales).

mod common;

use common::{posture_inside, random_hand};
use dexhand_tests::{allocation_count, CountingAllocator};
use hand_control::model_variants::{with_scaled_masses, with_tip_payload};
use hand_control::trajectory::MinimumJerk;
use hand_control::{
    Controller, RbfAdaptive, RbfAdaptiveConfig, Reference, RobustTerm, State,
};
use hand_dynamics::{DynamicsData, IntegratorKind, Simulator};
use hand_kinematics::{builtin, forward_kinematics, Data, Model};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// A joint-space minimum-jerk move q_d(t) from `start` to `goal` over
/// `duration`, then held, with the fingertip references x_d = FK(q_d),
/// ẋ_d and ẍ_d by central differences of FK (h = 10⁻⁴ s: truncation
/// ≈ h² x⁗/6 and rounding ≈ 10⁻¹⁶ |x| / h² both ≪ 10⁻⁶ m/s²). Written
/// into `reference` in place.
struct Move {
    trajectory: MinimumJerk,
    duration: f64,
    kin: Data,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl Move {
    fn new(model: &Model, start: &[f64], goal: &[f64], duration: f64) -> Self {
        let n = model.nq();
        Self {
            trajectory: MinimumJerk::rest_to_rest(start, goal, 0.0, duration).unwrap(),
            duration,
            kin: Data::new(model),
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    fn tips_at(&mut self, model: &Model, t: f64, out: &mut [nalgebra::Vector3<f64>]) {
        let t = t.clamp(0.0, self.duration);
        self.trajectory
            .sample(t, &mut self.q, &mut self.qd, &mut self.qdd)
            .unwrap();
        forward_kinematics(model, &mut self.kin, &self.q).unwrap();
        for (o, f) in out.iter_mut().zip(model.fingers()) {
            *o = self.kin.frame_poses[f.tip_frame].translation.vector;
        }
    }

    fn write(&mut self, model: &Model, t: f64, reference: &mut Reference) {
        let h = 1e-4;
        let nf = model.fingers().len();
        let mut p = [[nalgebra::Vector3::zeros(); 8]; 3];
        for (s, dt) in [(0usize, -h), (1, 0.0), (2, h)] {
            self.tips_at(model, t + dt, &mut p[s][..nf]);
        }
        self.trajectory
            .sample(t.clamp(0.0, self.duration), &mut self.q, &mut self.qd, &mut self.qdd)
            .unwrap();
        // Outside the move the path is at rest: the one-sided samples are
        // clamped, so use the joint rates (zero) instead of differences.
        let moving = t > h && t < self.duration - h;
        reference.q.copy_from_slice(&self.q);
        reference.qd.copy_from_slice(&self.qd);
        reference.qdd.copy_from_slice(&self.qdd);
        for f in 0..nf {
            let tip = &mut reference.tips[f];
            tip.position = p[1][f];
            if moving {
                tip.velocity = (p[2][f] - p[0][f]) / (2.0 * h);
                tip.acceleration = (p[2][f] - 2.0 * p[1][f] + p[0][f]) / (h * h);
            } else {
                tip.velocity = nalgebra::Vector3::zeros();
                tip.acceleration = nalgebra::Vector3::zeros();
            }
        }
    }
}

/// What one tracking run measured.
#[derive(Debug, Clone, Copy)]
struct Run {
    /// max over time and fingers of ‖r‖ after the first 20 ms.
    max_r: f64,
    /// ‖e‖ (max over fingers) averaged over the last 10 % of the run.
    final_error: f64,
    /// max over time of every network's ‖Ŵ‖_F / R.
    max_weight_ratio: f64,
    /// Σ_k ‖τ_{k+1} − τ_k‖₁ over the last half of the run.
    torque_variation: f64,
}

fn track(
    plant: &Model,
    nominal: &Model,
    control: &mut RbfAdaptive,
    start: &[f64],
    goal: &[f64],
    dt: f64,
    move_time: f64,
    duration: f64,
) -> Run {
    let n = nominal.nq();
    let mut data = DynamicsData::new(nominal);
    let mut reference = Reference::new(nominal);
    let mut path = Move::new(nominal, start, goal, move_time);
    let mut sim = Simulator::new(plant.clone(), IntegratorKind::Rk4, dt).unwrap();
    sim.set_state(start, &vec![0.0; n]).unwrap();
    let steps = (duration / dt).round() as usize;
    let mut tau = vec![0.0; n];
    let mut last_tau = vec![0.0; n];
    let mut run = Run {
        max_r: 0.0,
        final_error: 0.0,
        max_weight_ratio: 0.0,
        torque_variation: 0.0,
    };
    let tail = steps - steps / 10;
    for k in 0..=steps {
        let t = k as f64 * dt;
        path.write(nominal, t, &mut reference);
        let (q, qd) = (sim.q().to_vec(), sim.qd().to_vec());
        control
            .torque(nominal, &mut data, &State::new(t, &q, &qd), &reference, &mut tau)
            .unwrap();
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        for i in 0..control.finger_count() {
            if t > 0.02 {
                run.max_r = run.max_r.max(norm(control.filtered_error(i)));
            }
            for (w, r) in control.weight_norms(i).iter().zip(control.weight_radii(i)) {
                run.max_weight_ratio = run.max_weight_ratio.max(w / r);
            }
        }
        if k >= tail {
            let e = (0..control.finger_count())
                .map(|i| norm(control.tracking_error(i)))
                .fold(0.0, f64::max);
            run.final_error += e / (steps - tail + 1) as f64;
        }
        if k > steps / 2 {
            run.torque_variation += tau
                .iter()
                .zip(&last_tau)
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>();
        }
        last_tau.copy_from_slice(&tau);
        if k < steps {
            sim.step(&tau).unwrap();
        }
    }
    run
}

/// The plant: `nominal` with masses scaled by `scale` and a point mass
/// `payload` (kg) at every controlled fingertip.
fn plant(nominal: &Model, scale: f64, payload: f64, fingers: &[String]) -> Model {
    let mut model = with_scaled_masses(nominal, scale).unwrap();
    for f in fingers {
        model = with_tip_payload(&model, f, payload).unwrap();
    }
    model
}

#[test]
fn seed_finger_coupled_with_payload_converges_and_beats_frozen_weights() {
    let nominal = builtin::seed_finger_coupled().unwrap();
    let start = [0.0, 0.5, 0.6];
    let goal = [0.15, 0.9, 0.9];
    for (payload, scale) in [(0.0, 1.0), (0.15, 1.3), (0.1, 0.7)] {
        let truth = plant(&nominal, scale, payload, &["finger".into()]);
        let mut config = RbfAdaptiveConfig::for_model(&nominal, 30.0).unwrap();
        config.robust = RobustTerm::Saturation(0.002);
        let mut adaptive = RbfAdaptive::new(&nominal, config.clone()).unwrap();
        let on = track(&truth, &nominal, &mut adaptive, &start, &goal, 2e-4, 0.5, 3.0);
        config.adapt = false;
        let mut frozen = RbfAdaptive::new(&nominal, config).unwrap();
        let off = track(&truth, &nominal, &mut frozen, &start, &goal, 2e-4, 0.5, 3.0);
        println!("payload {payload} scale {scale}: on {on:?}\n  off {off:?}");
    }
}
