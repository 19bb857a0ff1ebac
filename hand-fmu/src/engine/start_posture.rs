//! The default start posture q₀ of an FMU: the start value of every `c.q0`
//! parameter (and of every `c.q_ref` set-point), where a run that sets
//! nothing begins.

use hand_kinematics::{JointLimits, Model};

/// The margin kept from each joint stop, as a fraction of the range.
pub const STOP_MARGIN: f64 = 0.1;

/// The margin (rad or m) kept from a finite stop of a coordinate whose
/// other side is unbounded (no range to take a fraction of).
pub const HALF_BOUNDED_MARGIN: f64 = 0.1;

/// q₀ of one coordinate: the neutral value 0 clamped into
/// [lower + m, upper − m], m = [`STOP_MARGIN`]·(upper − lower) when both
/// bounds are finite, else m = [`HALF_BOUNDED_MARGIN`] from the finite
/// bound (0 for a continuous joint); a zero-width range gives its one
/// value. So q₀ = 0 wherever 0 lies at least m inside the limits (the
/// neutral posture, unchanged for most hands) and is otherwise m inside the
/// nearer stop: never on a stop, where the default run would sit pressed
/// against it (`Model::neutral` clamps 0 onto the stop).
pub fn start_coordinate(limits: &JointLimits) -> f64 {
    let (lower, upper) = (limits.lower, limits.upper);
    let margin = if lower.is_finite() && upper.is_finite() {
        STOP_MARGIN * (upper - lower)
    } else {
        HALF_BOUNDED_MARGIN
    };
    let lo = if lower.is_finite() {
        lower + margin
    } else {
        f64::NEG_INFINITY
    };
    let hi = if upper.is_finite() {
        upper - margin
    } else {
        f64::INFINITY
    };
    if lo > hi {
        // A zero-width (or too narrow for the half-bounded margin) range:
        // its middle.
        return 0.5 * (lower + upper);
    }
    0.0_f64.max(lo).min(hi)
}

/// The default start posture of `model`: [`start_coordinate`] of every
/// coordinate's limits.
pub fn start_posture(model: &Model) -> Vec<f64> {
    model
        .coordinates()
        .iter()
        .map(|c| start_coordinate(&c.limits))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::{Instance, Quantity, VariableTable};
    use crate::settings::{Controller, Package, Settings};

    /// On every built-in hand and the real Allegro and LEAP hands, q₀ lies
    /// strictly inside every bounded range, at least the margin from both
    /// stops; it is the neutral 0 wherever 0 has that margin; and on some
    /// hand the neutral posture of `Model::neutral` was on a stop (what this
    /// rule exists to avoid).
    #[test]
    fn the_start_posture_is_inside_the_limits_away_from_the_stops() {
        let mut neutral_on_a_stop = Vec::new();
        for entry in dexhand_tests::TEST_MODELS {
            let source = dexhand_tests::model_source(entry).unwrap();
            let model = hand_kinematics::builtin::load(&source).unwrap();
            let q0 = start_posture(&model);
            let neutral = model.neutral();
            for (i, c) in model.coordinates().iter().enumerate() {
                let (l, u) = (c.limits.lower, c.limits.upper);
                let q = q0[i];
                assert!(q.is_finite(), "{entry} {}", c.name);
                if l.is_finite() && u.is_finite() && u > l {
                    let m = STOP_MARGIN * (u - l);
                    assert!(
                        q >= l + m - 1e-12 && q <= u - m + 1e-12 && q > l && q < u,
                        "{entry} {}: q₀ {q} not inside [{l}, {u}] by {m}",
                        c.name
                    );
                    if l + m <= 0.0 && 0.0 <= u - m {
                        assert_eq!(q, 0.0, "{entry} {}", c.name);
                    }
                    if neutral[i] == l || neutral[i] == u {
                        neutral_on_a_stop.push(format!("{entry} {}", c.name));
                    }
                } else if l.is_finite() || u.is_finite() {
                    assert!(q > l && q < u, "{entry} {}", c.name);
                }
            }
        }
        assert!(
            !neutral_on_a_stop.is_empty(),
            "some hand had its neutral posture on a stop"
        );
    }

    #[test]
    fn margins_of_unbounded_and_degenerate_ranges() {
        let limits = |lower, upper| JointLimits {
            lower,
            upper,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        };
        let inf = f64::INFINITY;
        assert_eq!(start_coordinate(&limits(-inf, inf)), 0.0);
        assert_eq!(start_coordinate(&limits(0.0, inf)), HALF_BOUNDED_MARGIN);
        assert_eq!(
            start_coordinate(&limits(-inf, -1.0)),
            -1.0 - HALF_BOUNDED_MARGIN
        );
        assert_eq!(start_coordinate(&limits(0.3, 0.3)), 0.3);
        assert_eq!(start_coordinate(&limits(0.0, 1.0)), 0.1);
        assert_eq!(start_coordinate(&limits(-2.0, -1.0)), -1.1);
        assert_eq!(start_coordinate(&limits(-1.0, 1.0)), 0.0);
    }

    /// The FMU starts where the rule says: the start values of `c.q0` and
    /// `c.q_ref` and the state after ExitInitializationMode are q₀.
    #[test]
    fn an_fmu_starts_at_the_start_posture() {
        let model = hand_kinematics::builtin::seed_hand().unwrap();
        let q0 = start_posture(&model);
        let settings = Settings::for_controller(Controller::Pd);
        let table = VariableTable::new(&model, &settings);
        for v in table.variables() {
            if let Quantity::InitialPosition(i) | Quantity::Setpoint(i) = v.quantity {
                assert_eq!(v.start, Some(q0[i]), "{}", v.name);
            }
        }
        let mut fmu = Instance::new(Package::new(model, settings).unwrap()).unwrap();
        fmu.enter_initialization_mode().unwrap();
        fmu.exit_initialization_mode().unwrap();
        assert_eq!(fmu.save_state().q, q0);
    }
}
