//! Paper 003's printed calibration of its finger: the no-load current and
//! speed of its Table 2 and the two polynomials fitted to its measurements,
//! F_s = 4.455·10⁻⁸ C³ − 3.825·10⁻⁵ C² + 0.015 C − 1.186 (N, C in mA; no
//! contact, F = 0, below 120 mA; fitted to 20 points) and
//! ω_s = −4.47·10⁻⁴ C² + 0.503 C − 38.27 (°/s, C in mA, fitted to Table 2).

use hand_dynamics::actuator::{CurrentCalibration, Polynomial};
use hand_dynamics::Result;

/// Table 2 of the paper: no-load drive current (mA) at 7 … 12 V.
pub const PUBLISHED_SPEED_TABLE_CURRENT_MA: [f64; 6] = [154.0, 186.0, 242.0, 356.0, 473.0, 584.0];
/// Table 2 of the paper: the matching joint speed (°/s).
pub const PUBLISHED_SPEED_TABLE_SPEED_DEG_S: [f64; 6] = [29.0, 38.0, 57.0, 86.0, 96.0, 103.0];

/// The paper's force law F_s(C_d) (N, C_d in mA), highest power first.
pub const PUBLISHED_FORCE_LAW: [f64; 4] = [4.455e-8, -3.825e-5, 0.015, -1.186];
/// The paper's speed law ω_s(C_d) (°/s, C_d in mA), highest power first.
pub const PUBLISHED_SPEED_LAW: [f64; 3] = [-4.47e-4, 0.503, -38.27];
/// The paper's dead zone: no contact below 120 mA (A).
pub const PUBLISHED_DEAD_ZONE: f64 = 0.120;
/// The highest current the paper reports anywhere, 584 mA (Table 2, 12 V),
/// taken as the top of its calibrated range (A): it gives no current range
/// for its 20 force points.
pub const PUBLISHED_MAX_CURRENT: f64 = 0.584;

/// The paper's laws in SI: the printed cubic force law in mA → N with its
/// 120 mA dead zone, the printed quadratic speed law in mA → °/s rescaled
/// to A → rad/s, valid up to [`PUBLISHED_MAX_CURRENT`].
///
/// The cubic is 0.140 N, not 0, at 120 mA (its root is near 102 mA): F
/// jumps from 0 to 0.14 N at the dead-zone edge, as the published law is
/// written.
///
/// ```
/// use hand_experiments::current_grasp::published_calibration;
/// let cal = published_calibration();
/// assert_eq!(cal.force(0.100), 0.0);
/// let c: f64 = 300.0; // mA
/// let f = 4.455e-8 * c.powi(3) - 3.825e-5 * c * c + 0.015 * c - 1.186;
/// assert!((cal.force(0.300) - f).abs() < 1e-12);
/// ```
pub fn published_calibration() -> CurrentCalibration {
    published_laws().expect("the printed laws are finite, with the range above the dead zone")
}

/// [`published_calibration`] built through the checked constructors.
fn published_laws() -> Result<CurrentCalibration> {
    // Printed in mA → N and mA → °/s; C = 1000 I.
    let per_milliamp = 1000.0;
    let degree = std::f64::consts::PI / 180.0;
    let force = Polynomial::from_descending(&PUBLISHED_FORCE_LAW)?.rescaled(per_milliamp, 1.0)?;
    let speed =
        Polynomial::from_descending(&PUBLISHED_SPEED_LAW)?.rescaled(per_milliamp, degree)?;
    CurrentCalibration::new(force, PUBLISHED_DEAD_ZONE, speed, PUBLISHED_MAX_CURRENT)
}
