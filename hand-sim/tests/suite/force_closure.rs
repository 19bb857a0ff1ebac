//! hand-control's force-closure prediction against the simulated hold of
//! random fingertip grasps (the prediction is an independent model: the
//! convex hull of friction-cone wrenches, no dynamics).
//!
//! Each grasp puts 2–4 stiff fingertips (a PD on a prismatic probe) on
//! random points of a cube's faces in zero gravity. A force-closure grasp
//! has internal forces: contact forces in the friction cones, normal
//! components ≥ 1, with zero net wrench (found by hand-control's
//! `distribute_forces`); the probes squeeze with those normal forces
//! (scaled to 2 N at most), or with equal forces when none exist. After
//! 0.3 s of squeezing the cube takes the twelve disturbance wrenches ±f eₖ
//! and ±τ eₖ in turn, 0.3 s each, and holds when it stays within 5 mm and
//! 10° of its settled pose. If every axis wrench can be resisted, the cone
//! of contact wrenches is the whole space, so "holds all twelve" is force
//! closure. The test asserts the sound direction (no grasp without force
//! closure holds) and reports the agreement rate over the grasps: force
//! closure is necessary for a hold, and with 2 N squeezes against 0.2 N
//! disturbances most of the force-closure grasps of this sample (small
//! Ferrari–Canny ε) still let the cube turn by more than 10°.

use hand_control::grasp::{
    distribute_forces, grasp_quality, Contact, DistributionObjective, GraspQualityOptions,
};
use hand_control::{Controller, Pid, Reference, State};
use hand_dynamics::DynamicsData;
use hand_sim::{probe_hand, Probe, SimObject, SimWorld};
use nalgebra::{Isometry3, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const HALF: f64 = 0.025;
const MU: f64 = 0.5;
const TIP_RADIUS: f64 = 0.006;
const STIFFNESS: f64 = 2000.0;
const SQUEEZE: f64 = 2.0;
const DISTURBANCE: f64 = 0.2;

/// A random point on a random face of the cube (within 80 % of the face)
/// and the face's outward normal.
fn random_contact(rng: &mut ChaCha8Rng) -> (Vector3<f64>, Vector3<f64>) {
    let axis = rng.random_range(0..3);
    let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    let mut point = Vector3::zeros();
    for k in 0..3 {
        point[k] = if k == axis {
            sign * HALF
        } else {
            rng.random_range(-0.8..0.8) * HALF
        };
    }
    let mut normal = Vector3::zeros();
    normal[axis] = sign;
    (point, normal)
}

/// Normal forces of a balanced internal force c = c₀ + d (c₀: unit normal
/// forces, d in the cones with G d = −G c₀), scaled to SQUEEZE at most;
/// equal forces when d does not exist.
fn squeeze_forces(contacts: &[Contact]) -> Vec<f64> {
    let mut wrench = Vector6::zeros();
    for c in contacts {
        let torque = c.position.cross(&c.normal);
        wrench += Vector6::new(
            c.normal.x, c.normal.y, c.normal.z, torque.x, torque.y, torque.z,
        );
    }
    match distribute_forces(contacts, MU, &wrench, DistributionObjective::MinimumNorm) {
        Ok(d) if d.residual < 1e-6 => {
            let normals: Vec<f64> = (0..contacts.len())
                .map(|i| 1.0 + d.components[3 * i])
                .collect();
            let largest = normals.iter().cloned().fold(0.0, f64::max);
            normals.iter().map(|f| SQUEEZE * f / largest).collect()
        }
        _ => vec![SQUEEZE; contacts.len()],
    }
}

/// Simulates the grasp: true when the cube withstands all twelve wrenches.
fn holds(contacts: &[(Vector3<f64>, Vector3<f64>)], squeeze: &[f64]) -> bool {
    let cube: SimObject = format!("box:x=50mm,y=50mm,z=50mm,m=100g,mu={MU},e=0")
        .parse()
        .unwrap();
    let gap = 2e-4;
    let probes: Vec<Probe> = contacts
        .iter()
        .map(|(p, n)| Probe {
            start: p + n * (TIP_RADIUS + gap),
            direction: -n,
        })
        .collect();
    let hand = probe_hand("probes", &probes, TIP_RADIUS, 0.02, 0.1).unwrap();
    let nq = hand.nq();
    let mut world = SimWorld::new(Vector3::zeros(), 1e-3).unwrap();
    let object = world.add_object(&cube, &Isometry3::identity()).unwrap();
    let fingers = world
        .add_hand(&hand, &Isometry3::identity(), &vec![0.0; nq])
        .unwrap();
    // Each probe's target lies squeeze / stiffness inside its face.
    let target: Vec<f64> = squeeze.iter().map(|f| gap + f / STIFFNESS).collect();
    let mut pd = Pid::pd(&hand, &vec![STIFFNESS; nq], &vec![20.0; nq]).unwrap();
    let reference = Reference::hold(&hand, &target).unwrap();
    let mut data = DynamicsData::new(&hand);
    let (mut q, mut qd, mut tau) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    let torque = DISTURBANCE * HALF;
    let mut wrenches = vec![(Vector3::zeros(), Vector3::zeros())];
    for k in 0..3 {
        for sign in [1.0, -1.0] {
            let e = Vector3::ith(k, sign);
            wrenches.push((e * DISTURBANCE, Vector3::zeros()));
            wrenches.push((Vector3::zeros(), e * torque));
        }
    }
    let mut settled = world.pose(object);
    for (w, (force, moment)) in wrenches.into_iter().enumerate() {
        if w == 1 {
            settled = world.pose(object);
        }
        world.push_object(object, &force, &moment);
        for _ in 0..300 {
            world.hand_state(fingers, &mut q, &mut qd).unwrap();
            pd.torque(
                &hand,
                &mut data,
                &State::new(world.time(), &q, &qd),
                &reference,
                &mut tau,
            )
            .unwrap();
            world.set_hand_torques(fingers, &tau).unwrap();
            if world.step().is_err() {
                return false;
            }
            let pose = world.pose(object);
            let moved = (pose.translation.vector - settled.translation.vector).norm();
            let turned = (settled.rotation.inverse() * pose.rotation).angle();
            let (limit, turn_limit) = if w == 0 { (0.02, 30f64) } else { (5e-3, 10f64) };
            if moved > limit || turned > turn_limit.to_radians() {
                return false;
            }
        }
    }
    true
}

#[test]
fn force_closure_predicts_the_simulated_hold_of_random_fingertip_grasps() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut options = GraspQualityOptions::default();
    options.mu = MU;
    let trials = 60;
    let (mut agree, mut closures, mut holds_count, mut false_holds) = (0, 0, 0, 0);
    for trial in 0..trials {
        let fingers = 2 + trial % 3;
        let contacts: Vec<_> = (0..fingers).map(|_| random_contact(&mut rng)).collect();
        let analysed: Vec<Contact> = contacts
            .iter()
            .map(|(p, n)| Contact::point(*p, -n))
            .collect();
        let quality = grasp_quality(&analysed, &options).unwrap();
        let held = holds(&contacts, &squeeze_forces(&analysed));
        eprintln!(
            "trial {trial}: {fingers} fingers, force closure {}, held {held}",
            quality.force_closure
        );
        closures += quality.force_closure as usize;
        holds_count += held as usize;
        agree += (quality.force_closure == held) as usize;
        false_holds += (held && !quality.force_closure) as usize;
    }
    let rate = agree as f64 / trials as f64;
    eprintln!(
        "{trials} random grasps: {closures} force closure, {holds_count} held in simulation, agreement {:.1} %",
        100.0 * rate
    );
    assert!(
        closures > 5 && closures < trials - 5,
        "the sample has both kinds of grasp"
    );
    assert_eq!(false_holds, 0, "a grasp without force closure held");
    assert!(holds_count > 0, "some force-closure grasp holds");
    assert!(rate >= 0.75, "agreement {rate}");
}
