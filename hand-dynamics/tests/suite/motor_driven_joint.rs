//! A DC motor at constant voltage driving a simulated joint: the joint
//! settles at the motor's closed-form no-load speed, and against a spring
//! it stalls where the stall torque is reached.

use hand_dynamics::actuator::{DcMotor, DcMotorParameters};
use hand_dynamics::{IntegratorKind, Simulator};
use hand_kinematics::Pose;
use hand_kinematics::{JointSpec, LinkInertia, Model, ModelBuilder};
use nalgebra::{Matrix3, Vector3};

/// A hinge about the vertical axis (gravity does no work).
fn turntable() -> Model {
    let mut b = ModelBuilder::new("turntable");
    let mut spec = JointSpec::revolute("spin", None, Pose::identity(), Vector3::z(), -100.0, 100.0);
    spec.inertia = LinkInertia {
        mass: 0.3,
        com: Vector3::new(0.04, 0.0, 0.0),
        inertia: Matrix3::from_diagonal(&Vector3::new(1e-4, 1e-4, 2e-4)),
    };
    b.add_joint(spec).unwrap();
    b.build().unwrap()
}

fn motor() -> DcMotor {
    DcMotor::new(DcMotorParameters {
        torque_constant: 0.0125,
        back_emf_constant: 0.0125,
        resistance: 8.0,
        inductance: 0.0,
        rotor_inertia: 0.0,
        viscous_friction: 2e-6,
        static_friction: 1.5e-4,
        gear_ratio: 100.0,
        gear_efficiency: 0.7,
    })
    .unwrap()
}

#[test]
fn joint_settles_at_the_no_load_speed() {
    let motor = motor();
    let voltage = 6.0;
    let mut sim = Simulator::new(turntable(), IntegratorKind::Rk4, 1e-4).unwrap();
    // L = 0: the current follows the voltage and the back-EMF at once.
    let traj = sim
        .run(0.2, |_, _, qd, tau| {
            let current = motor.steady_state_current(voltage, qd[0]);
            tau[0] = motor.joint_torque(current, qd[0]);
        })
        .unwrap();
    let expected = motor.no_load_speed(voltage);
    // Time constant I / (η N² (K_t K_e / R + B)) ≈ 4.5 ms: settled after 0.2 s.
    assert!(
        (sim.qd()[0] - expected).abs() < 1e-9 * expected,
        "{} vs {expected}",
        sim.qd()[0]
    );
    // The speed rises monotonically from rest and never overshoots.
    for w in traj.qd.windows(2) {
        assert!(w[1][0] >= w[0][0] - 1e-12 && w[1][0] <= expected * (1.0 + 1e-12));
    }
}

#[test]
fn joint_against_a_spring_stalls_at_the_stall_torque() {
    let motor = motor();
    let (voltage, stiffness) = (6.0, 5.0);
    let mut sim = Simulator::new(turntable(), IntegratorKind::Rk4, 1e-4).unwrap();
    sim.run(1.0, |_, q, qd, tau| {
        let current = motor.steady_state_current(voltage, qd[0]);
        tau[0] = motor.joint_torque(current, qd[0]) - stiffness * q[0];
    })
    .unwrap();
    // Back-EMF damping c = η N² (K_t K_e / R + B) ≈ 0.15 N·m·s: overdamped,
    // slow pole k / c ≈ 33 s⁻¹, settled after 1 s.
    // At rest the spring holds the stall torque η N (K_t V / R − τ_f).
    let stall = motor.stall_torque(voltage);
    assert!(sim.qd()[0].abs() < 1e-9);
    assert!(
        (stiffness * sim.q()[0] - stall).abs() < 1e-9 * stall,
        "{} vs {stall}",
        stiffness * sim.q()[0]
    );
}
