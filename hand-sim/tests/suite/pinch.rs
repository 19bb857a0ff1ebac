//! A two-finger pinch in rapier against Coulomb's law (an independent
//! reference in closed form): two fingertips squeeze a box with normal
//! force N each; friction holds the weight m g only when 2 μ N > m g, so
//! the box is held at N = 1.1 m g / (2 μ) and slips at 0.9 m g / (2 μ).

use crate::common::{pinch_hand, TIP_RADIUS};
use hand_sim::{ObjectContacts, SimObject, SimWorld};
use nalgebra::{Isometry3, Vector3};

const G: f64 = 9.81;

struct Pinch {
    /// Downward travel of the box after 0.5 s (m).
    drop: f64,
    /// Mean normal force per fingertip over the last 0.1 s (N).
    normal_force: f64,
}

fn pinch(mass: f64, mu: f64, squeeze: f64) -> Pinch {
    let half = 0.02;
    let object: SimObject = format!("box:x=40mm,y=40mm,z=40mm,m={mass},mu={mu},e=0")
        .parse()
        .unwrap();
    let gap = 5e-4;
    let reach = half + TIP_RADIUS + gap;
    let hand = pinch_hand(reach);
    let mut world = SimWorld::new(Vector3::new(0.0, 0.0, -G), 1e-3).unwrap();
    let box_handle = world.add_object(&object, &Isometry3::identity()).unwrap();
    let fingers = world
        .add_hand(&hand, &Isometry3::identity(), &[0.0, 0.0])
        .unwrap();
    let mut contacts = ObjectContacts::new();
    let mut normal_sum = 0.0;
    let mut samples = 0;
    for k in 0..500 {
        world
            .set_hand_torques(fingers, &[squeeze, squeeze])
            .unwrap();
        world.step().unwrap();
        if k >= 400 {
            world.object_contacts(box_handle, &mut contacts);
            normal_sum += contacts.links().iter().map(|l| l.normal_force).sum::<f64>() / 2.0;
            samples += 1;
        }
    }
    Pinch {
        drop: -world.pose(box_handle).translation.vector.z,
        normal_force: normal_sum / samples as f64,
    }
}

#[test]
fn a_pinch_holds_a_box_only_above_m_g_over_two_mu() {
    for (mass, mu) in [(0.1, 0.5), (0.2, 0.8), (0.3, 0.4)] {
        let threshold = mass * G / (2.0 * mu);
        let held = pinch(mass, mu, 1.1 * threshold);
        let slipped = pinch(mass, mu, 0.9 * threshold);
        eprintln!(
            "m = {mass} kg, μ = {mu}: N* = {threshold:.3} N; at 1.1 N*: drop {:.2} mm, N = {:.3} N; at 0.9 N*: drop {:.1} mm",
            held.drop * 1e3,
            held.normal_force,
            slipped.drop * 1e3
        );
        assert!(held.drop < 5e-3, "held at 1.1 N*: dropped {} m", held.drop);
        assert!(
            (held.normal_force - 1.1 * threshold).abs() < 0.05 * threshold,
            "the fingertip normal force {} N is the squeeze {} N",
            held.normal_force,
            1.1 * threshold
        );
        assert!(
            slipped.drop > 2e-2,
            "slips at 0.9 N*: dropped only {} m",
            slipped.drop
        );
    }
}
