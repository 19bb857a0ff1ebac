//! A compliant object at the fingertip: a spring-damper half-space.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use hand_check::{check_non_negative, check_positive, invalid};
use hand_control::Result;

/// A foam-like object whose surface is the plane through `surface` with
/// outward normal −n (n points into the object): penetration
/// δ = n · (x − x_s) of the fingertip x, and the normal force
///
/// F = max(0, k δ + c δ̇) for δ > 0, F = 0 otherwise,
///
/// pushing the fingertip along −n (k stiffness N/m, c damping N·s/m; the
/// clamp keeps the damper from pulling the finger back: no adhesion).
///
/// ```
/// use hand_experiments::current_grasp::CompliantObject;
/// use nalgebra::Vector3;
/// let foam = CompliantObject::new(2e3, 10.0, Vector3::zeros(), Vector3::x()).unwrap();
/// let (depth, force) = foam.force(&Vector3::new(1e-3, 0.0, 0.0), &Vector3::new(0.01, 0.0, 0.0));
/// assert!((depth - 1e-3).abs() < 1e-15);
/// assert!((force - (2e3 * 1e-3 + 10.0 * 0.01)).abs() < 1e-12);
/// assert_eq!(foam.force(&Vector3::new(-1e-3, 0.0, 0.0), &Vector3::zeros()).1, 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CompliantObject {
    /// Stiffness k (N/m).
    pub stiffness: f64,
    /// Damping c (N·s/m).
    pub damping: f64,
    /// A point x_s of the surface (world, m).
    pub surface: Vector3<f64>,
    /// Unit normal n into the object (world).
    pub normal: Vector3<f64>,
}

impl CompliantObject {
    /// Checks k > 0, c ≥ 0, a finite surface point and a non-zero normal
    /// (normalised here).
    pub fn new(
        stiffness: f64,
        damping: f64,
        surface: Vector3<f64>,
        normal: Vector3<f64>,
    ) -> Result<Self> {
        check_positive("object stiffness", stiffness)?;
        check_non_negative("object damping", damping)?;
        if !surface.iter().all(|v| v.is_finite()) {
            return Err(
                invalid("object surface point", format!("{surface:?} is not finite")).into(),
            );
        }
        let length = normal.norm();
        if !(length.is_finite() && length > 0.0) {
            return Err(invalid("object normal", format!("{normal:?} has no direction")).into());
        }
        Ok(Self {
            stiffness,
            damping,
            surface,
            normal: normal / length,
        })
    }

    /// (δ, F) at fingertip position `x` and velocity `v`.
    pub fn force(&self, x: &Vector3<f64>, v: &Vector3<f64>) -> (f64, f64) {
        let depth = self.normal.dot(&(x - self.surface));
        if depth <= 0.0 {
            return (depth, 0.0);
        }
        let rate = self.normal.dot(v);
        (
            depth,
            (self.stiffness * depth + self.damping * rate).max(0.0),
        )
    }
}
