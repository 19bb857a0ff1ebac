//! The text form of a grasp trial's outcome: the verdict, the largest
//! displacement, rotation and penetration, and the last sample's status and
//! per-finger forces.

use std::fmt;

use crate::grasp::GraspOutcome;

impl fmt::Display for GraspOutcome {
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let gains = match (self.stiffness, self.damping) {
            (Some(kp), Some(kd)) => format!(", K_p = {kp:.3e}, K_d = {kd:.3e}"),
            _ => String::new(),
        };
        writeln!(
            out,
            "{} grasping {} ({}{gains}): {}",
            self.model,
            self.object,
            self.controller,
            if self.held { "held" } else { "not held" }
        )?;
        let lost = match self.failed_push.as_deref() {
            Some(p @ ("lift" | "hold")) => format!("; lost in the {p}"),
            Some(p) => format!("; lost at the {p} push"),
            None => String::new(),
        };
        writeln!(
            out,
            "  largest displacement {:.2} mm, rotation {:.2}°, penetration {:.2} mm{lost}",
            self.displacement * 1e3,
            self.rotation_deg,
            self.max_penetration * 1e3,
        )?;
        if let Some(last) = self.samples.last() {
            writeln!(out, "  at t = {:.3} s: {:?}", last.time, last.status)?;
            for (finger, force) in self.fingers.iter().zip(&last.finger_forces) {
                writeln!(out, "    {finger:<10} {force:8.3} N")?;
            }
            writeln!(out, "    {:<10} {:8.3} N", "palm", last.palm_force)?;
        }
        Ok(())
    }
}
