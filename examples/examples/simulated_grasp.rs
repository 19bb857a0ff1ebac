//! A grasp simulated by hand-sim: the modular hand, palm up, closes on the
//! built-in plastic cylinder (50 g) under joint PD with gravity
//! compensation, holds it under gravity, then resists six short pushes
//! (±x, ±y, ±z, 0.1 s each). Prints whether the cylinder was held and
//! each link's contact force in the hold, and checks Newton's law on the
//! resting cylinder: the hand's contact forces carry its weight,
//! Σ F + m g = 0 (averaged over the last 0.1 s of the hold, which smooths
//! the solver's step-to-step ripple).
//!
//! `cargo run --release -p dexhand-examples --example simulated_grasp`

use hand_sim::builtin_objects;
use hand_sim::grasp::{run_grasp_trial, GraspConfig, GraspPlacement, TrialPhase};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = hand_kinematics::builtin::modular_hand()?;
    let object =
        builtin_objects::by_name("plastic-cylinder").ok_or("no built-in plastic-cylinder")?;
    // The nominal placement: the object in the palm's hollow.
    let placement = GraspPlacement::new(&model, &object)?;
    let config = {
        let mut c = GraspConfig::default();
        c.hold_duration = 0.6;
        c.push_duration = 0.1;
        c.record_every = 1;
        c
    };
    let outcome = run_grasp_trial(&model, &object, &placement, &config)?;
    println!(
        "{} holding {} ({:.0} g): held {}, displacement {:.2} mm, rotation {:.2}°, \
         deepest penetration {:.2} mm",
        outcome.model,
        outcome.object,
        object.mass() * 1e3,
        outcome.held,
        outcome.displacement * 1e3,
        outcome.rotation_deg,
        outcome.max_penetration * 1e3,
    );

    let hold: Vec<_> = outcome
        .samples
        .iter()
        .filter(|s| s.phase == TrialPhase::Hold)
        .collect();
    let window = &hold[hold.len().saturating_sub(100)..];
    let last = window.last().ok_or("no hold samples")?;
    println!("contact forces at t = {:.3} s:", last.time);
    for contact in last.contacts.iter().filter(|c| c.touching) {
        let f = Vector3::from(contact.force);
        println!(
            "  {:<22} normal {:7.4} N, friction {:7.4} N, |F| {:7.4} N",
            contact.link,
            contact.normal_force,
            contact.friction_force,
            f.norm()
        );
    }

    let total: Vector3<f64> = window
        .iter()
        .flat_map(|s| &s.contacts)
        .map(|c| Vector3::from(c.force))
        .sum::<Vector3<f64>>()
        / window.len() as f64;
    let weight = object.mass() * config.gravity;
    let imbalance = (total + weight).norm() / weight.norm();
    println!(
        "Σ F = ({:.4}, {:.4}, {:.4}) N against m g = {:.4} N: |Σ F + m g| / m g = {imbalance:.1e}",
        total.x,
        total.y,
        total.z,
        weight.norm(),
    );

    if !outcome.held {
        return Err(format!("the cylinder was lost ({:?})", outcome.failed_push).into());
    }
    if imbalance > 0.05 {
        return Err(format!(
            "the contact forces miss the weight by {:.1} %",
            imbalance * 100.0
        )
        .into());
    }
    Ok(())
}
