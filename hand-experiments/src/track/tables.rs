//! The text form of a [`TrackReport`]: the tables `dexhand control track`
//! prints, ours beside paper 002's.

use std::fmt;

use super::{TrackReport, COUNTS_PER_RAD, DT, OMEGA, PAPER_CONSTANT, PAPER_PAYLOAD};

/// Milliseconds with one decimal, `never` when absent.
fn fmt_ms(v: Option<f64>) -> String {
    v.map_or("never".into(), |v| format!("{v:.1}"))
}

impl fmt::Display for TrackReport {
    /// The setup and assumptions, then per test (move under payloads,
    /// speed steps, constant speeds) our rows beside the paper's.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self;
        writeln!(
        out,
        "paper 002 finger tests on `{}` finger `{}` (encoder {:.0} counts/rad: {}; control {} kHz, ω = {} rad/s; rotor J_m = {:.3e} kg·m², J_m N² = {:.3e} kg·m²)",
        r.model,
        r.finger,
        COUNTS_PER_RAD,
        r.assumptions.encoder,
        1e-3 / DT,
        OMEGA,
        r.assumptions.rotor_inertia_kg_m2,
        r.assumptions.reflected_armature_kg_m2
    )?;
        writeln!(
            out,
            "\npoint-to-point move 0 -> 10000 pulses (cruise 100 pulses/ms), ours | paper"
        )?;
        writeln!(
            out,
            "{:<16} {:>7} | {:>9} {:>6} | {:>9} {:>6} | {:>8} {:>8} {:>6} | {:>9}",
            "controller",
            "load g",
            "err pulse",
            "paper",
            "speed dev%",
            "paper",
            "settle",
            "incr ms",
            "paper",
            "overshoot%"
        )?;
        for row in &r.point_to_point {
            let paper = PAPER_PAYLOAD.iter().find(|p| p.0 == row.payload_g);
            let cell = |f: fn(&(f64, f64, f64, f64)) -> f64| {
                paper.map_or("-".to_string(), |p| format!("{}", f(p)))
            };
            writeln!(
                out,
                "{:<16} {:>7} | {:>9.0} {:>6} | {:>10.2} {:>6} | {:>8} {:>8} {:>6} | {:>6.2} (<5)",
                row.controller,
                row.payload_g,
                row.position_error_pulses,
                cell(|p| p.2),
                row.speed_deviation_percent,
                cell(|p| p.1),
                fmt_ms(row.settling_ms),
                fmt_ms(row.settling_increase_ms),
                cell(|p| p.3),
                row.overshoot_percent
            )?;
        }
        writeln!(
        out,
        "\nspeed steps (pulses/ms), overshoot % of the step and settling ms (±5 % of the step); paper: up < 5 % ~10 ms, down < 3 % ~12 ms"
    )?;
        for row in &r.speed_steps {
            writeln!(
                out,
                "{:<16} {:>4} -> {:<4} overshoot {:>6.1} %  settling {:>6} ms",
                row.controller,
                row.from,
                row.to,
                row.overshoot_percent,
                fmt_ms(row.settling_ms)
            )?;
        }
        writeln!(
            out,
            "\nconstant speed (pulses/ms, 1 ms windows), ours | paper"
        )?;
        for row in &r.constant_speed {
            let paper = PAPER_CONSTANT.iter().find(|p| p.0 == row.target);
            writeln!(
                out,
                "{:<16} {:>4}: mean error {:>+6.2} std {:>5.2} | paper ±{} std {}",
                row.controller,
                row.target,
                row.mean_error,
                row.std,
                paper.map_or(0.0, |p| p.1),
                paper.map_or(0.0, |p| p.2)
            )?;
        }
        Ok(())
    }
}
