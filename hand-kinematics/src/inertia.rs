//! Rigid-body inertia of a link.

use crate::Pose;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Mass, centre of mass and rotational inertia of one link, in its body frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkInertia {
    /// Mass m (kg).
    pub mass: f64,
    /// Centre of mass c in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

/// The relative tolerance of [`LinkInertia::definiteness_error`] and
/// [`LinkInertia::triangle_violation`]: a bound may be missed by this
/// fraction of tr(I).
const PHYSICAL_TOLERANCE: f64 = 1e-6;

impl Default for LinkInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl LinkInertia {
    /// A massless link.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// Why the dynamics cannot use this inertia, or `None` when they can:
    /// I must be symmetric and positive semi-definite (principal moments
    /// λ₁ ≤ λ₂ ≤ λ₃ with λ₁ ≥ 0), each to 10⁻⁶ tr(I).
    /// The entries are assumed finite.
    pub fn definiteness_error(&self) -> Option<String> {
        let i = &self.inertia;
        let tolerance = self.tolerance();
        let asymmetry = (i - i.transpose()).amax();
        if asymmetry > tolerance {
            return Some(format!(
                "the inertia matrix is not symmetric (|I − Iᵀ| = {asymmetry:e})"
            ));
        }
        let [l1, l2, l3] = self.principal_moments();
        (l1 < -tolerance).then(|| {
            format!(
                "the inertia matrix is not positive semi-definite (principal moments {l1:e}, {l2:e}, {l3:e})"
            )
        })
    }

    /// By how much this (symmetric, positive semi-definite) inertia breaks
    /// the triangle inequality of its principal moments, λ₁ + λ₂ ≥ λ₃
    /// (λ₃ = ∫(x² + y²) dm ≤ ∫(x² + z²) dm + ∫(y² + z²) dm in the principal
    /// axes), as the fraction (λ₃ − λ₁ − λ₂) / tr(I); `None` when it holds
    /// to 10⁻⁶ tr(I). The dynamics do not need the inequality, but no mass
    /// distribution breaks it.
    pub fn triangle_violation(&self) -> Option<f64> {
        let [l1, l2, l3] = self.principal_moments();
        (l1 + l2 < l3 - self.tolerance()).then(|| (l3 - l1 - l2) / self.inertia.trace())
    }

    /// The principal moments λ₁ ≤ λ₂ ≤ λ₃ of the symmetric part of I.
    fn principal_moments(&self) -> [f64; 3] {
        let symmetric = (self.inertia + self.inertia.transpose()) * 0.5;
        let mut moments = symmetric.symmetric_eigenvalues();
        moments.as_mut_slice().sort_by(f64::total_cmp);
        [moments[0], moments[1], moments[2]]
    }

    /// The absolute tolerance of the consistency checks.
    fn tolerance(&self) -> f64 {
        PHYSICAL_TOLERANCE * self.inertia.trace().abs()
    }

    /// Solid cylinder of mass `m`, radius `r` from body point `a` to body point
    /// `b`: I_axis = m r²/2, I_perp = m (3r² + L²)/12, about the midpoint.
    pub fn solid_cylinder(mass: f64, radius: f64, a: Vector3<f64>, b: Vector3<f64>) -> Self {
        let seg = b - a;
        let length = seg.norm();
        let i_axis = 0.5 * mass * radius * radius;
        let i_perp = mass * (3.0 * radius * radius + length * length) / 12.0;
        let inertia = if length > 0.0 {
            let u = seg / length;
            // I = i_perp·(1 − u uᵀ) + i_axis·u uᵀ
            Matrix3::identity() * i_perp + (u * u.transpose()) * (i_axis - i_perp)
        } else {
            Matrix3::identity() * i_perp
        };
        Self {
            mass,
            com: (a + b) * 0.5,
            inertia,
        }
    }

    /// Solid box of mass `m` and full edge lengths `size`, centred at `center`:
    /// I_xx = m (y² + z²)/12, and so on.
    pub fn solid_box(mass: f64, size: Vector3<f64>, center: Vector3<f64>) -> Self {
        let (x2, y2, z2) = (size.x * size.x, size.y * size.y, size.z * size.z);
        Self {
            mass,
            com: center,
            inertia: Matrix3::from_diagonal(&Vector3::new(y2 + z2, x2 + z2, x2 + y2))
                * (mass / 12.0),
        }
    }

    /// The same body seen from a frame in which its current frame sits at
    /// `pose`: c' = R c + p, I' = R I Rᵀ.
    pub fn transformed(&self, pose: &Pose) -> Self {
        let r = pose.rotation;
        Self {
            mass: self.mass,
            com: pose
                .transform_point(&nalgebra::Point3::from(self.com))
                .coords,
            inertia: r.matrix() * self.inertia * r.matrix().transpose(),
        }
    }

    /// Two bodies rigidly joined, both in the same frame. The combined
    /// inertia about the combined centre of mass follows the parallel-axis
    /// theorem I = Σ Iₖ + mₖ (‖dₖ‖² 1 − dₖ dₖᵀ), dₖ = cₖ − c.
    pub fn merged(&self, other: &Self) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Self::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &Self| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Self {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }
}
