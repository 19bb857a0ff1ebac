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
