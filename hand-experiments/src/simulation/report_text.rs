//! The text form of a [`SimulationReport`] (what `dexhand simulate`
//! prints after its notes).

use std::fmt;

use super::SimulationReport;

impl fmt::Display for SimulationReport {
    /// The model, steps, step and scheme; each coordinate's final q and q̇
    /// (degrees and rad for a revolute coordinate, mm otherwise); the
    /// energies at the end and the start; the grasp energy Σ∫τ·q̇ dt and
    /// the applied work; each fingertip's RMSE (mm) of a minimum-jerk run.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self;
        writeln!(
            out,
            "model {}: {} steps of {} s ({:?}), t = {:.6} s",
            r.model, r.steps, r.dt, r.integrator, r.time
        )?;
        writeln!(out, "final posture:")?;
        for c in &r.final_state {
            if c.revolute {
                writeln!(
                    out,
                    "  {:<16} q = {:>10.4} deg ({:>9.5} rad)  qd = {:>10.5} rad/s",
                    c.name,
                    c.q.to_degrees(),
                    c.q,
                    c.qd
                )?;
            } else {
                writeln!(
                    out,
                    "  {:<16} q = {:>10.4} mm  qd = {:>10.5} m/s",
                    c.name,
                    1e3 * c.q,
                    c.qd
                )?;
            }
        }
        let ([t0, v0], [t1, v1]) = (r.start_energy, r.final_energy);
        writeln!(
            out,
            "energy: kinetic {t1:.6e} J, potential {v1:.6e} J, total {:.6e} J (start {:.6e} J)",
            t1 + v1,
            t0 + v0
        )?;
        writeln!(
            out,
            "grasp energy (trapezoidal Σ∫τ·qd dt) {:.6e} J, applied work {:.6e} J",
            r.grasp_energy, r.applied_work
        )?;
        if let Some(rmse) = &r.fingertip_rmse {
            writeln!(
                out,
                "fingertip RMSE against the forward kinematics of the minimum-jerk reference:"
            )?;
            for tip in rmse {
                writeln!(out, "  {:<16} {:.6} mm", tip.finger, 1e3 * tip.rmse)?;
            }
        }
        Ok(())
    }
}
