//! A contact set's grasp quality as a report: the contact model and the
//! wrench-space options beside [`GraspQuality`]'s force closure, ε and
//! volume, serialisable, with its text table as [`fmt::Display`].

use std::fmt;

use serde::Serialize;

use super::wrench_space::{GraspQuality, GraspQualityOptions};

/// The quality of a set of point or soft-finger contacts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraspQualityReport {
    /// Number of contacts.
    pub contacts: usize,
    /// Contact model: `point` or `soft_finger`.
    pub model: &'static str,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Edges per friction cone.
    pub edges: usize,
    /// Torsional friction γ of the soft fingers (absent for point contacts).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torsional_friction: Option<f64>,
    /// Torque scale λ used (1/m).
    pub torque_scale: f64,
    /// Number of primitive wrenches.
    pub wrench_count: usize,
    /// Affine rank of the wrench set.
    pub rank: usize,
    /// Origin strictly inside the hull.
    pub force_closure: bool,
    /// Ferrari–Canny ε.
    pub epsilon: f64,
    /// 6-D hull volume.
    pub volume: f64,
}

impl GraspQualityReport {
    /// The report of `quality`, computed for `contacts` contacts under
    /// `options`, soft fingers of torsional friction γ when
    /// `soft_finger` is `Some(γ)`.
    pub fn new(
        contacts: usize,
        options: &GraspQualityOptions,
        soft_finger: Option<f64>,
        quality: &GraspQuality,
    ) -> Self {
        Self {
            contacts,
            model: if soft_finger.is_some() {
                "soft_finger"
            } else {
                "point"
            },
            mu: options.mu,
            edges: options.edges,
            torsional_friction: soft_finger,
            torque_scale: quality.torque_scale,
            wrench_count: quality.wrench_count,
            rank: quality.rank,
            force_closure: quality.force_closure,
            epsilon: quality.epsilon,
            volume: quality.volume,
        }
    }
}

impl fmt::Display for GraspQualityReport {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            out,
            "grasp of {} {} contacts, μ = {}, {} cone edges",
            self.contacts, self.model, self.mu, self.edges
        )?;
        if let Some(gamma) = self.torsional_friction {
            writeln!(out, "  torsional friction γ  {gamma} m")?;
        }
        writeln!(out, "  torque scale λ        {:.6} 1/m", self.torque_scale)?;
        writeln!(
            out,
            "  primitive wrenches    {} (rank {})",
            self.wrench_count, self.rank
        )?;
        let closure = if self.force_closure { "yes" } else { "no" };
        writeln!(out, "  force closure         {closure}")?;
        writeln!(out, "  epsilon (ε)           {:.6e}", self.epsilon)?;
        writeln!(out, "  volume                {:.6e}", self.volume)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{grasp_quality, Contact};
    use super::*;
    use nalgebra::Vector3;

    /// Six soft fingers on the faces of a cube are force closure; the report
    /// carries the quality's numbers and names the contact model.
    #[test]
    fn the_report_carries_the_quality_and_names_the_model() {
        let contacts: Vec<Contact> = (0..6)
            .map(|k| {
                let mut n = Vector3::zeros();
                n[k / 2] = if k % 2 == 0 { 1.0 } else { -1.0 };
                Contact::soft_finger(-0.02 * n, n, 0.01)
            })
            .collect();
        let options = GraspQualityOptions {
            mu: 0.5,
            edges: 6,
            torque_scale: None,
        };
        let quality = grasp_quality(&contacts, &options).unwrap();
        let report = GraspQualityReport::new(6, &options, Some(0.01), &quality);
        assert_eq!(report.model, "soft_finger");
        assert!(report.force_closure && report.epsilon == quality.epsilon);
        assert_eq!(report.wrench_count, quality.wrench_count);
        let text = report.to_string();
        assert!(text.starts_with("grasp of 6 soft_finger contacts, μ = 0.5, 6 cone edges\n"));
        assert!(text.contains("  torsional friction γ  0.01 m\n"), "{text}");
        assert!(text.contains("  force closure         yes\n"), "{text}");
        let point = GraspQualityReport::new(6, &options, None, &quality);
        assert!(!point.to_string().contains("torsional"));
    }
}
