//! Which inputs each output depends on directly (FMI `<ModelStructure>`
//! `dependencies`): an importer that couples FMUs needs it to tell a real
//! algebraic loop from a false one.
//!
//! An output depends directly on an input when changing the input changes
//! the output read by the next GetReal, before any DoStep:
//! - q, q̇, fingertip positions and the kinetic energy are functions of the
//!   state alone: no direct feedthrough (no dependencies);
//! - `c.tau_applied` (τᵢ) is the controller law at the current state:
//!   without a controller τᵢ is the input `c.tau`; PD:
//!   τᵢ = k_p (q_ref,ᵢ − qᵢ) − k_d q̇ᵢ + Σ_f (J_fᵀ F_d,f)ᵢ depends on q_ref,ᵢ
//!   and on the force set-points of the fingers that coordinate i moves;
//!   computed torque: τᵢ = Σ_j Mᵢⱼ(q) q̈_des,ⱼ + … depends on q_ref,ⱼ,
//!   q̇_ref,ⱼ, q̈_ref,ⱼ of every j with Mᵢⱼ ≢ 0 — a joint of i is an ancestor
//!   of (or is) a joint of j or the other way round (in a kinematic tree the
//!   composite-rigid-body Mᵢⱼ of two joints on different branches is 0) —
//!   and on the same force set-points as PD;
//! - `c.tau_ext` = Σ_f (J_fᵀ F_ext,f)ᵢ depends on the external forces of
//!   the fingers that coordinate i moves ((J_f)ᵢ ≢ 0 only for the
//!   coordinates of finger f).

use hand_kinematics::Model;

use crate::engine::{Causality, Quantity, VariableTable};
use crate::settings::Controller;

/// The value references of the inputs that variable `vr` of `table`
/// depends on directly, ascending (see the module rule); empty for a
/// variable without direct feedthrough and for every non-output.
pub fn direct_dependencies(
    model: &Model,
    table: &VariableTable,
    controller: Controller,
    vr: u32,
) -> Vec<u32> {
    let Some(v) = table.get(vr) else {
        return Vec::new();
    };
    if v.causality != Causality::Output {
        return Vec::new();
    }
    let moves = |finger: usize, i: usize| model.fingers()[finger].coordinates.contains(&i);
    let wanted = |q: Quantity| -> bool {
        match (v.quantity, q) {
            (Quantity::AppliedTorque(i), Quantity::Torque(j)) => i == j,
            (Quantity::AppliedTorque(i), Quantity::Setpoint(j)) => match controller {
                Controller::ComputedTorque => mass_coupled(model, i, j),
                _ => i == j,
            },
            (
                Quantity::AppliedTorque(i),
                Quantity::SetpointVelocity(j) | Quantity::SetpointAcceleration(j),
            ) => mass_coupled(model, i, j),
            (Quantity::AppliedTorque(i), Quantity::ForceSetpoint { finger, .. }) => {
                moves(finger, i)
            }
            (Quantity::ExternalTorque(i), Quantity::ExternalForce { finger, .. }) => {
                moves(finger, i)
            }
            _ => false,
        }
    };
    table
        .variables()
        .iter()
        .filter(|input| input.causality == Causality::Input && wanted(input.quantity))
        .map(|input| input.value_reference)
        .collect()
}

/// True when the mass-matrix entry Mᵢⱼ of coordinates i and j is not
/// structurally zero: some joint driven by i is an ancestor of, or is, some
/// joint driven by j, or the other way round.
fn mass_coupled(model: &Model, i: usize, j: usize) -> bool {
    let joints = model.joints();
    let driven = |c: usize| {
        (0..joints.len())
            .filter(move |&k| joints[k].coupling.coordinate == c)
            .collect::<Vec<usize>>()
    };
    let ancestor_or_self = |a: usize, mut b: usize| loop {
        if a == b {
            return true;
        }
        match joints[b].parent {
            Some(p) => b = p,
            None => return false,
        }
    };
    let (ji, jj) = (driven(i), driven(j));
    ji.iter().any(|&a| {
        jj.iter()
            .any(|&b| ancestor_or_self(a, b) || ancestor_or_self(b, a))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use hand_dynamics::{crba, DynamicsData};

    use crate::settings::Settings;

    /// The structural rule against the mass matrix itself at a generic
    /// posture: Mᵢⱼ ≠ 0 ⇒ mass_coupled(i, j) on every built-in hand (the
    /// rule may keep an entry that the geometry zeroes, e.g. perpendicular
    /// axes: a dependency too many is safe, one too few is not), and on the
    /// hand the rule leaves fingers uncoupled.
    #[test]
    fn mass_coupling_is_the_nonzero_pattern_of_the_mass_matrix() {
        for name in ["seed_finger", "seed_finger_coupled", "seed_hand"] {
            let model = hand_kinematics::builtin::by_name(name).unwrap();
            let n = model.nq();
            let q: Vec<f64> = (0..n)
                .map(|i| {
                    let l = model.coordinates()[i].limits;
                    l.lower + (0.31 + 0.037 * (i % 7) as f64) * (l.upper - l.lower)
                })
                .collect();
            let mut data = DynamicsData::new(&model);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let mut coupled = 0;
            for i in 0..n {
                for j in 0..n {
                    let nonzero = m[(i, j)].abs() > 1e-14;
                    let rule = mass_coupled(&model, i, j);
                    assert!(!nonzero || rule, "{name} M[{i},{j}] = {}", m[(i, j)]);
                    coupled += usize::from(rule && i != j);
                }
            }
            assert!(coupled > 0, "{name}");
            if name == "seed_hand" {
                assert!(coupled < n * (n - 1), "fingers are not all coupled");
            }
        }
    }

    #[test]
    fn only_torques_have_direct_feedthrough() {
        let model = hand_kinematics::builtin::seed_hand().unwrap();
        for controller in [Controller::None, Controller::Pd, Controller::ComputedTorque] {
            let table = VariableTable::new(&model, &Settings::for_controller(controller));
            for v in table.variables() {
                let deps = direct_dependencies(&model, &table, controller, v.value_reference);
                let name = |vr: u32| table.get(vr).unwrap().name.clone();
                match v.quantity {
                    Quantity::AppliedTorque(i) => {
                        let c = &model.coordinates()[i].name;
                        let own = match controller {
                            Controller::None => format!("{c}.tau"),
                            _ => format!("{c}.q_ref"),
                        };
                        assert!(deps.iter().any(|&d| name(d) == own), "{}", v.name);
                        assert_eq!(
                            deps.iter().any(|&d| name(d).contains(".f_ref_")),
                            controller != Controller::None
                                && model.fingers().iter().any(|f| f.coordinates.contains(&i)),
                            "{}",
                            v.name
                        );
                        assert!(!deps.iter().any(|&d| name(d).contains("f_ext")));
                    }
                    Quantity::ExternalTorque(_) => {
                        assert!(!deps.is_empty(), "{}", v.name);
                        assert!(deps.iter().all(|&d| name(d).contains(".f_ext_")));
                    }
                    _ => assert!(deps.is_empty(), "{}: {deps:?}", v.name),
                }
            }
        }
    }
}
