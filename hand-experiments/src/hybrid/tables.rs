//! The text form of a [`HybridReport`]: the Markdown tables `dexhand
//! control hybrid` prints.

use std::fmt;

use super::{HybridReport, SIM_DT};

impl fmt::Display for HybridReport {
    /// The setup (EMG, network, law, walls), the streamed model's scores,
    /// joint tracking q_d − q, fingertip force F_contact − F_d during the
    /// hold, the glove debounce and paper 000 beside ours.
    fn fmt(&self, out: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r = self;
        writeln!(
            out,
            "# paper 000 hybrid posture/force: {}, glove + {:?} EMG, {} s\n",
            r.model, r.emg, r.duration_s
        )?;
        writeln!(out, "EMG: {}", r.emg_description)?;
        writeln!(
            out,
            "network: {} ({} inputs, hidden {:?}, {} epochs)",
            r.network.origin, r.network.inputs, r.network.hidden, r.network.epochs
        )?;
        writeln!(
        out,
        "law: tau = sum J^T F_d + Kp (q_d - q) + Kd (qd_d - qd) + G, Kp {} N·m/rad, Kd {} N·m·s/rad, 1 kHz; RK4 {} ms",
        r.kp,
        r.kd,
        SIM_DT * 1e3
    )?;
        writeln!(
        out,
        "walls: k {} N/m, c {} N·s/m, at the fingertips of the hold posture; hold {:.2}–{:.2} s; F_d = share · {} N · clamp(y, 0, 1) (thumb share 1, fingers 1/4)\n",
        r.wall_stiffness, r.wall_damping, r.hold_s[0], r.hold_s[1], r.max_force_n
    )?;
        if let Some(st) = &r.streaming {
            writeln!(out, "## Saved model streamed over the whole recording\n")?;
            writeln!(out, "pipeline: {}", st.pipeline)?;
            writeln!(
                out,
                "normalisation fitted on {}; channel rotation {}",
                st.calibration, st.rotation
            )?;
            writeln!(
            out,
            "force MAE {:.3} (normalised; target ≤ {}), R² {:.3}, accuracy {:.1} % on {} scored of {} estimated windows",
            st.mae, st.mae_target, st.r_squared, st.accuracy_percent, st.scored_windows, st.estimated_windows
        )?;
            writeln!(
                out,
                "stream vs batch predict: max |difference| {:.1e}",
                st.max_stream_batch_difference
            )?;
            let l = &st.latency;
            writeln!(
            out,
            "latency: filters {:.1} ms (group delay at {:.0} Hz) + window centre {:.1} ms = {:.1} ms; an estimate every {:.0} ms, {:.1} ms behind the force it estimates\n",
            l.filters_ms, l.at_hz, l.window_ms, l.total_ms, l.hop_ms, l.behind_force_ms
        )?;
        }
        writeln!(out, "## Joint tracking q_d − q (whole run)\n")?;
        writeln!(out, "| finger | RMS (deg) | max (deg) |")?;
        writeln!(out, "|---|---|---|")?;
        for j in &r.joint_tracking {
            writeln!(
                out,
                "| {} | {:.3} | {:.3} |",
                j.finger, j.rms_deg, j.max_deg
            )?;
        }
        writeln!(
            out,
            "\n## Fingertip force during the hold (F_contact − F_d)\n"
        )?;
        writeln!(
            out,
            "| finger | mean F_d (N) | mean F_contact (N) | RMS error (N) | RMS error (%) |"
        )?;
        writeln!(out, "|---|---|---|---|---|")?;
        for f in &r.force_tracking {
            writeln!(
                out,
                "| {} | {:.3} | {:.3} | {:.3} | {} |",
                f.finger,
                f.mean_desired_n,
                f.mean_contact_n,
                f.rms_error_n,
                f.rms_error_percent
                    .map_or("—".to_string(), |p| format!("{p:.1}"))
            )?;
        }
        let d = &r.debounce;
        writeln!(out, "\n## Glove debounce ({:.1}°)\n", d.threshold_deg)?;
        writeln!(
        out,
        "| raw glove samples | raw joint values | debounced target changes | samples with a change |"
    )?;
        writeln!(out, "|---|---|---|---|")?;
        writeln!(
            out,
            "| {} | {} | {} | {} |",
            d.glove_samples, d.raw_joint_values, d.debounced_changes, d.samples_with_change
        )?;
        writeln!(out, "\n## Paper 000 beside ours\n")?;
        writeln!(out, "| quantity | paper 000 | ours |")?;
        writeln!(out, "|---|---|---|")?;
        for p in &r.paper {
            writeln!(out, "| {} | {} | {} |", p.quantity, p.paper, p.ours)?;
        }
        Ok(())
    }
}
