//! Reach a pinch with two fingertips of the seed hand by inverse kinematics,
//! check the posture for self-collision, and compute the joint torques that
//! hold it against gravity while the fingertips squeeze with 1 N.
//!
//! `cargo run --release -p dexhand-examples --example pinch_and_hold`

use hand_dynamics::{gravity, rnea_with_wrenches, DynamicsData, ExternalWrench};
use hand_kinematics::{builtin, forward_kinematics, Data, IkOptions, IkSolver, IkTarget};
use hand_kinematics::{CollisionModel, CollisionOptions};
use nalgebra::Vector3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = builtin::seed_hand()?;
    let mut data = Data::new(&model);
    let finger = |name: &str| {
        model
            .fingers()
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.tip_frame)
    };
    let (thumb, index) = (
        finger("thumb").ok_or("no thumb")?,
        finger("index").ok_or("no index")?,
    );

    // Two reachable points 9 mm apart in front of the palm (a pinch posture
    // the `dexhand demo` tour finds), from a half-closed start.
    let targets = [
        IkTarget::position(thumb, Vector3::new(0.03085, 0.02814, 0.03984)),
        IkTarget::position(index, Vector3::new(0.03417, 0.02562, 0.04783)),
    ];
    let mut q = model.neutral().as_slice().to_vec();
    for c in model
        .fingers()
        .iter()
        .flat_map(|f| f.coordinates.iter().skip(1))
    {
        q[*c] = 0.5;
    }
    let mut solver = IkSolver::new(&model, targets.len());
    let report = solver.solve(&model, &mut data, &targets, &mut q, &IkOptions::default())?;
    println!(
        "IK: converged {} after {} iterations, worst tip error {:.3} mm",
        report.converged,
        report.iterations,
        report.max_position_error * 1e3
    );

    forward_kinematics(&model, &mut data, &q)?;
    // The seed hand's 7 mm link capsules are fatter than real phalanges: at a
    // 9 mm pinch the distal links overlap, and the check says which.
    let mut collision = CollisionModel::new(&model)?;
    let contacts = collision.self_collision(&model, &data, &CollisionOptions::default())?;
    println!(
        "self-collision: {} pair(s) closer than 0.5 mm, minimum distance {:.2} mm",
        contacts.colliding().count(),
        contacts.min_distance() * 1e3
    );

    // Holding torque: gravity alone, then with each tip pressed by 1 N
    // towards the other (the reaction of the pinched object).
    let mut dynamics = DynamicsData::new(&model);
    let g = gravity(&model, &mut dynamics, &q)?.to_vec();
    let tip = |f: usize| data.frame_poses[f].translation.vector;
    let squeeze = (tip(index) - tip(thumb)).normalize();
    let wrenches = [
        ExternalWrench {
            frame: thumb,
            force: -squeeze,
            torque: Vector3::zeros(),
        },
        ExternalWrench {
            frame: index,
            force: squeeze,
            torque: Vector3::zeros(),
        },
    ];
    let zeros = vec![0.0; model.nq()];
    let hold = rnea_with_wrenches(&model, &mut dynamics, &q, &zeros, &zeros, &wrenches)?.to_vec();
    println!(
        "{:<12} {:>12} {:>14}",
        "coordinate", "gravity N·m", "+ pinch N·m"
    );
    for (c, coordinate) in model.coordinates().iter().enumerate() {
        if coordinate.name.starts_with("thumb") || coordinate.name.starts_with("index") {
            println!("{:<12} {:>12.5} {:>14.5}", coordinate.name, g[c], hold[c]);
        }
    }
    Ok(())
}
