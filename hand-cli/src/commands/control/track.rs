//! `dexhand control track`: paper 002's finger tests (RBF controller) in
//! simulation (`hand_experiments::track`, whose module documentation states
//! every choice where the paper is silent): the 10 000-pulse point-to-point
//! move under fingertip payloads, the speed-step test and the
//! constant-speed test, with the RBF adaptive law beside PD + gravity and
//! computed torque. The arguments become a [`TrackConfig`],
//! [`run_track`] runs it, and its report is printed as tables or JSON, the
//! move's position error drawn with `--png`.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use hand_experiments::track::{
    run_track, TrackConfig, TrackController, TrackReport, COUNTS_PER_RAD, DT, OMEGA,
    PAPER_CONSTANT, PAPER_PAYLOAD, ROTOR_INERTIA,
};

use super::experiment_error::experiment_error;
use crate::commands::{load_model, parse_list};
use crate::error::{CliError, CliResult};

/// Arguments of `dexhand control track`.
#[derive(Args, Debug)]
pub struct TrackArgs {
    /// Built-in model, D-H hand file or URDF (default: paper 002's hand).
    #[arg(default_value = "biomimetic_hand")]
    pub model: String,
    /// The one-coordinate (one-motor) finger under test.
    #[arg(long, default_value = "index")]
    pub finger: String,
    /// `rbf-adaptive`, `pd`, `computed-torque` or `all`.
    #[arg(long, default_value = "all")]
    pub controller: String,
    /// Fingertip payloads (g), comma-separated, each in [0, 1000].
    #[arg(long, default_value = "0,50,100,150")]
    pub payload_g: String,
    /// Print JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Write a PNG of the move's position error (pulses) against time.
    #[arg(long)]
    pub png: Option<PathBuf>,
    /// Rotor inertia J_m of the finger motor (kg·m², motor side), reflected
    /// through the 64:1 gear as the armature J_m N² of every joint the
    /// model gives none (plant and nominal model alike); default
    /// 2.44e-9 (J_m N² = 1e-5 kg·m²). A 13 mm coreless DC motor has about
    /// 6e-8.
    #[arg(long, default_value_t = ROTOR_INERTIA, allow_hyphen_values = true)]
    pub rotor_inertia: f64,
}

/// The argument a field of [`TrackConfig`] comes from.
fn argument(input: &'static str) -> &'static str {
    match input {
        "finger" => "--finger",
        "controllers" => "--controller",
        "payloads_g" => "--payload-g",
        "rotor_inertia" => "--rotor-inertia",
        stage => stage,
    }
}

/// Runs the experiment.
pub fn run(args: &TrackArgs, out: &mut dyn Write) -> CliResult<()> {
    let controllers = match args.controller.as_str() {
        "all" => TrackController::ALL.to_vec(),
        name => vec![TrackController::from_name(name).ok_or_else(|| {
            CliError::argument(
                "--controller",
                format!("`{name}` is not one of rbf-adaptive, pd, computed-torque, all"),
            )
        })?],
    };
    let mut config = TrackConfig::default();
    config.finger = args.finger.clone();
    config.controllers = controllers;
    config.payloads_g = parse_list("--payload-g", &args.payload_g)?;
    config.rotor_inertia = args.rotor_inertia;
    let model = load_model(&args.model)?;
    let report = run_track(model, &config).map_err(|e| experiment_error(e, argument))?;
    if let Some(path) = &args.png {
        draw_png!(path, plot, &report)?;
    }
    if args.json {
        crate::output::print_json(out, &report)?;
        return Ok(());
    }
    print_tables(&report, out)
}

fn fmt_ms(v: Option<f64>) -> String {
    v.map_or("never".into(), |v| format!("{v:.1}"))
}

fn print_tables(r: &TrackReport, out: &mut dyn Write) -> CliResult<()> {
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

#[cfg(feature = "plot")]
fn plot(path: &std::path::Path, r: &TrackReport) -> CliResult<()> {
    use plotters::prelude::*;
    crate::plot::register_fonts()?;
    let err = |e: String| CliError::Write {
        what: "track plot".into(),
        path: path.display().to_string(),
        source: e.into(),
    };
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let (lo, hi) = r
        .point_to_point
        .iter()
        .flat_map(|row| row.error_trace.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (lo, hi) = if lo < hi { (lo, hi) } else { (-1.0, 1.0) };
    let duration = r
        .point_to_point
        .first()
        .map_or(0.5, |row| row.error_trace.len() as f64 * DT);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "10 000-pulse move: reference - position (pulses)",
            (crate::plot::FONT, 24),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..duration * 1e3, lo..hi)
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("time (ms)")
        .y_desc("error (pulses)")
        .draw()
        .map_err(|e| err(e.to_string()))?;
    for (i, row) in r.point_to_point.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(
                row.error_trace
                    .iter()
                    .enumerate()
                    .step_by(10)
                    .map(|(k, v)| (k as f64 * DT * 1e3, *v)),
                colour,
            ))
            .map_err(|e| err(e.to_string()))?
            .label(format!("{} {} g", row.controller, row.payload_g))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
