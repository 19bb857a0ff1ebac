//! The text form of a [`CurrentGraspReport`]: the tables `dexhand control
//! current-grasp` prints, and the title they share with its PNG.

use std::fmt;

use super::{CalibrationChoice, CurrentGraspReport};

impl CurrentGraspReport {
    /// `current-feedback grasp: MODEL FINGER, F_d = … N, k = … N/m` (the
    /// tables' and the PNG's title).
    pub fn title(&self) -> String {
        let r = self;
        format!(
            "current-feedback grasp: {} {}, F_d = {} N, k = {} N/m",
            r.model, r.finger, r.target_force, r.stiffness
        )
    }
}

/// `value · scale` with `decimals` decimals, `—` when absent.
fn opt(value: Option<f64>, scale: f64, decimals: usize) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{:.decimals$}", scale * v))
}

impl fmt::Display for CurrentGraspReport {
    /// The title; the setup; contact time and angle (true vs the loop's);
    /// the grasp force (target, held, read from the current); our F(C)
    /// beside the paper's with the current bands; Table 2 ours beside the
    /// paper's; the phase times.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self;
        writeln!(out, "{}", r.title())?;
        writeln!(
        out,
        "  driven coordinate {} (lever arm {:.1} mm); object c = {} N·s/m at {} mm of fingertip travel = {:.2}° of the joint",
        r.coordinate, r.lever_arm_mm, r.damping, r.object_distance_mm, r.object_angle_deg
    )?;
        writeln!(
            out,
            "  calibration of the loop: {}",
            match r.calibration {
                CalibrationChoice::Plant =>
                    "plant (the paper's procedure repeated on the simulated finger)",
                CalibrationChoice::Published => "published (the paper's printed polynomials)",
            }
        )?;
        writeln!(out)?;
        writeln!(out, "contact                       true        loop")?;
        writeln!(
            out,
            "  time (s)                    {:<11} onset {}, confirmed {}",
            opt(r.true_contact_time, 1.0, 4),
            opt(r.detected_onset_time, 1.0, 4),
            opt(r.detected_time, 1.0, 4)
        )?;
        writeln!(
            out,
            "  angle (deg)                 {:<11} {} (ω(C)·T_d), error {} %",
            opt(r.true_contact_angle_deg, 1.0, 2),
            opt(r.estimated_contact_angle_deg, 1.0, 2),
            opt(r.angle_error, 100.0, 1)
        )?;
        writeln!(out, "  paper: {}", r.paper.angle_claim)?;
        writeln!(out)?;
        writeln!(out, "grasp force")?;
        writeln!(
            out,
            "  target F_d                  {} N  →  C* = F⁻¹(F_d) = {:.1} mA",
            r.target_force, r.target_current_ma
        )?;
        writeln!(
            out,
            "  held (mean of last 0.3 s)   {} N, error {} %",
            opt(r.held_force, 1.0, 4),
            opt(r.force_error, 100.0, 2)
        )?;
        writeln!(
            out,
            "  read from the current F(C)  {} N",
            opt(r.estimated_force, 1.0, 4)
        )?;
        writeln!(out)?;
        writeln!(
            out,
            "force law F(C) (C in mA → N)          ours                      paper"
        )?;
        let poly = |c: &[f64; 4]| {
            format!(
                "{:+.3e} C³ {:+.3e} C² {:+.4} C {:+.3}",
                c[0], c[1], c[2], c[3]
            )
        };
        writeln!(out, "  ours   {}", poly(&r.force_law_ma))?;
        writeln!(out, "  paper  {}", poly(&r.paper.force_law_ma))?;
        writeln!(
            out,
            "  no contact below           {:>7.1} mA (dead zone)        {} mA",
            r.dead_zone_ma, r.paper.no_contact_below_ma
        )?;
        writeln!(
        out,
        "  free closing current       {:>7.1} mA (at 9 V)           (9 V row of Table 2: 242 mA)",
        r.free_current_ma
    )?;
        writeln!(
            out,
            "  initial contact            held at {:.1} mA             {}–{} mA",
            r.target_current_ma, r.paper.initial_contact_ma[0], r.paper.initial_contact_ma[1]
        )?;
        writeln!(
            out,
            "  tightening                 linear (DC motor at stall)    > {} mA",
            r.paper.tightening_above_ma
        )?;
        writeln!(out)?;
        writeln!(
            out,
            "Table 2, no-load current and speed      ours               paper"
        )?;
        writeln!(out, "  V      mA      °/s        mA      °/s")?;
        for (row, paper) in r.table_2.iter().zip(&r.paper.table_2) {
            writeln!(
                out,
                "  {:<4}  {:>6.1}  {:>6.1}     {:>6.0}  {:>6.0}",
                row.voltage, row.current_ma, row.speed_deg_s, paper[1], paper[2]
            )?;
        }
        writeln!(out)?;
        writeln!(
            out,
            "phases: contact at {} s, holding at {} s, releasing at {} s",
            opt(r.phase_times.contact, 1.0, 3),
            opt(r.phase_times.holding, 1.0, 3),
            opt(r.phase_times.releasing, 1.0, 3)
        )?;
        Ok(())
    }
}
