//! A model's summary as text (`dexhand info`): its joints with their
//! couplings, coordinates, frames, fingers, geometries and mass.

use std::fmt;

use crate::{FrameKind, JointKind, JointLimits, Model, Shape};

/// The whole summary of a model: `format!("{}", ModelSummary(&model))`.
#[derive(Debug, Clone, Copy)]
pub struct ModelSummary<'a>(pub &'a Model);

/// The joint table of a model: type, axis, limits and coupling
/// θ = ratio·q + offset, one line per joint.
#[derive(Debug, Clone, Copy)]
pub struct JointTable<'a>(pub &'a Model);

/// Total mass m = m_base + Σ_j m_j (kg).
pub fn total_mass(model: &Model) -> f64 {
    model.base_inertia().mass + model.joints().iter().map(|j| j.inertia.mass).sum::<f64>()
}

/// Limits as `[lo, hi] deg ([lo, hi] rad)` for revolute joints and
/// `[lo, hi] mm` for prismatic ones.
pub fn format_limits(kind: JointKind, limits: &JointLimits) -> String {
    match kind {
        JointKind::Revolute => format!(
            "[{:7.1}, {:7.1}] deg ([{:7.4}, {:7.4}] rad)",
            limits.lower.to_degrees(),
            limits.upper.to_degrees(),
            limits.lower,
            limits.upper
        ),
        JointKind::Prismatic => format!(
            "[{:7.1}, {:7.1}] mm ([{:7.4}, {:7.4}] m)",
            limits.lower * 1e3,
            limits.upper * 1e3,
            limits.lower,
            limits.upper
        ),
    }
}

fn kind_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

fn body_name(model: &Model, parent: Option<usize>) -> &str {
    match parent {
        Some(j) => &model.joints()[j].body_name,
        None => model.base_name(),
    }
}

fn shape_text(shape: &Shape) -> String {
    match shape {
        Shape::Capsule {
            half_length,
            radius,
        } => format!(
            "capsule length {:.1} mm radius {:.1} mm",
            2e3 * half_length,
            1e3 * radius
        ),
        Shape::Cuboid { half_extents } => format!(
            "box {:.1} × {:.1} × {:.1} mm",
            2e3 * half_extents.x,
            2e3 * half_extents.y,
            2e3 * half_extents.z
        ),
        Shape::Sphere { radius } => format!("sphere radius {:.1} mm", 1e3 * radius),
        Shape::Cylinder {
            half_length,
            radius,
        } => format!(
            "cylinder length {:.1} mm radius {:.1} mm",
            2e3 * half_length,
            1e3 * radius
        ),
        Shape::ConvexHull { vertices } => format!("convex hull of {} vertices", vertices.len()),
    }
}

impl fmt::Display for ModelSummary<'_> {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let model = self.0;
        writeln!(
            out,
            "model {}: {} joints, {} coordinates, {} frames, {} fingers, {} geometries, base `{}`",
            model.name,
            model.nj(),
            model.nq(),
            model.frames().len(),
            model.fingers().len(),
            model.geometries().len(),
            model.base_name()
        )?;
        write!(out, "{}", JointTable(model))?;
        writeln!(out, "coordinates (q order):")?;
        for (i, c) in model.coordinates().iter().enumerate() {
            let kind = model.joints()[c.joint].kind;
            writeln!(
                out,
                "  q{i:<3} {:<22} {}",
                c.name,
                format_limits(kind, &c.limits)
            )?;
        }
        writeln!(out, "frames:")?;
        for f in model.frames() {
            let kind = match f.kind {
                FrameKind::Body => "body",
                FrameKind::Fingertip => "fingertip",
                FrameKind::Operational => "operational",
            };
            let p = f.placement.translation.vector * 1e3;
            writeln!(
                out,
                "  {:<24} {:<11} on {:<22} at ({:7.1}, {:7.1}, {:7.1}) mm",
                f.name,
                kind,
                body_name(model, f.parent),
                p.x,
                p.y,
                p.z
            )?;
        }
        writeln!(
            out,
            "fingers (a tip marked estimated is the far end of the distal link's geometry):"
        )?;
        for finger in model.fingers() {
            let joints: Vec<&str> = finger
                .joints
                .iter()
                .map(|&j| model.joints()[j].name.as_str())
                .collect();
            let coords: Vec<String> = finger.coordinates.iter().map(|c| format!("q{c}")).collect();
            let tip = &model.frames()[finger.tip_frame].name;
            let tip = if finger.tip_estimated {
                format!("{tip} (estimated)")
            } else {
                tip.clone()
            };
            writeln!(
                out,
                "  {:<10} tip {:<16} joints {} | coordinates {}",
                finger.name,
                tip,
                joints.join(", "),
                coords.join(", ")
            )?;
        }
        writeln!(out, "geometries:")?;
        for g in model.geometries() {
            writeln!(
                out,
                "  {:<24} on {:<22} {}",
                g.name,
                body_name(model, g.parent),
                shape_text(&g.shape)
            )?;
        }
        writeln!(
            out,
            "total mass: {:.4} kg (base {:.4} kg)",
            total_mass(model),
            model.base_inertia().mass
        )?;
        Ok(())
    }
}

impl fmt::Display for JointTable<'_> {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let model = self.0;
        writeln!(out, "joints:")?;
        for (j, joint) in model.joints().iter().enumerate() {
            let a = joint.axis.into_inner();
            let c = joint.coupling;
            let leader = &model.coordinates()[c.coordinate];
            let coupling = if leader.joint == j {
                format!("q{} (independent)", c.coordinate)
            } else {
                format!(
                    "θ = {:.4}·q{} {:+.4} (follows {})",
                    c.ratio, c.coordinate, c.offset, leader.name
                )
            };
            writeln!(
                out,
                "  {j:>2} {:<20} {:<9} axis ({:5.2}, {:5.2}, {:5.2}) {} {}",
                joint.name,
                kind_name(joint.kind),
                a.x,
                a.y,
                a.z,
                format_limits(joint.kind, &joint.limits),
                coupling
            )?;
        }
        Ok(())
    }
}
