//! The PNG of `dexhand simulate`: q(t) of every coordinate (degrees for
//! revolute, millimetres for prismatic coordinates) in the upper panel, the
//! kinetic, potential and total energy (J) in the lower one, each with a
//! legend. Text uses the embedded DejaVu Sans of [`crate::style`].

use std::path::Path;

use hand_dynamics::Trajectory;
use hand_kinematics::{JointKind, Model};
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, Area, DrawResult, COLOURS, FONT};

/// Width of the legend strip right of each panel (pixels).
const LEGEND_WIDTH: u32 = 300;

/// One curve: label, colour, dashed, points (t, value).
struct Curve {
    label: String,
    colour: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

/// The curve of coordinate `i`: colours cycle through [`COLOURS`], dashed
/// on the second cycle so that up to twenty coordinates stay distinct.
fn coordinate_curve(model: &Model, trajectory: &Trajectory, i: usize) -> Curve {
    let c = &model.coordinates()[i];
    let revolute = model.joints()[c.joint].kind == JointKind::Revolute;
    let (scale, unit) = if revolute {
        (180.0 / std::f64::consts::PI, "deg")
    } else {
        (1e3, "mm")
    };
    Curve {
        label: format!("{} ({unit})", c.name),
        colour: COLOURS[i % COLOURS.len()],
        dashed: (i / COLOURS.len()) % 2 == 1,
        points: trajectory
            .time
            .iter()
            .zip(&trajectory.q)
            .map(|(t, q)| (*t, scale * q[i]))
            .collect(),
    }
}

fn energy_curves(trajectory: &Trajectory) -> Vec<Curve> {
    let series = |label: &str, colour: RGBColor, f: &dyn Fn(usize) -> f64| Curve {
        label: label.to_string(),
        colour,
        dashed: false,
        points: (0..trajectory.len())
            .map(|k| (trajectory.time[k], f(k)))
            .collect(),
    };
    vec![
        series("kinetic T", COLOURS[0], &|k| trajectory.kinetic[k]),
        series("potential V", COLOURS[1], &|k| trajectory.potential[k]),
        series("total T + V", BLACK, &|k| {
            trajectory.kinetic[k] + trajectory.potential[k]
        }),
    ]
}

/// Range of the curves' values with 5 % margin (a unit span around a
/// constant).
fn value_range(curves: &[Curve]) -> std::ops::Range<f64> {
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| &c.points)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return -1.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * (1.0 + hi.abs().max(lo.abs())) {
        0.05 * span
    } else {
        0.5 * (1.0 + lo.abs()) * 1e-3
    };
    (lo - pad)..(hi + pad)
}

fn draw_error(path: &Path, e: impl std::error::Error + Send + Sync + 'static) -> PlotError {
    PlotError::new("simulation plot", path, e)
}

/// Writes a 1400 × 1000 PNG at `path`: the title, q(t) of every coordinate
/// and T, V, T + V against time, each panel with its legend on the right.
pub fn plot_trajectory(
    path: &Path,
    title: &str,
    model: &Model,
    trajectory: &Trajectory,
) -> Result<()> {
    register_fonts()?;
    let coordinates: Vec<Curve> = (0..model.nq())
        .map(|i| coordinate_curve(model, trajectory, i))
        .collect();
    let energies = energy_curves(trajectory);
    let end = trajectory.time.last().copied().unwrap_or(1.0);
    let start = trajectory.time.first().copied().unwrap_or(0.0);
    let t_range = start..end.max(start + 1e-9);
    let root = BitMapBackend::new(path, (1400, 1000)).into_drawing_area();
    let draw = || -> DrawResult {
        root.fill(&WHITE)?;
        let (header, body) = root.split_vertically(60);
        let title_style =
            TextStyle::from((FONT, 28).into_font().style(FontStyle::Bold)).color(&BLACK);
        header.draw_text(title, &title_style, (30, 15))?;
        let (upper, lower) = body.split_vertically(560);
        let q_label = if coordinates.iter().all(|c| c.label.ends_with("(deg)")) {
            "q (deg)"
        } else {
            "q (deg or mm)"
        };
        draw_panel(
            &upper,
            "joint coordinates q(t)",
            q_label,
            t_range.clone(),
            &coordinates,
        )?;
        draw_panel(&lower, "energy", "energy (J)", t_range.clone(), &energies)?;
        root.present()
    };
    draw().map_err(|e| draw_error(path, e))
}

fn draw_panel(
    area: &Area<'_>,
    caption: &str,
    y_label: &str,
    t_range: std::ops::Range<f64>,
    curves: &[Curve],
) -> DrawResult {
    let (width, _) = area.dim_in_pixel();
    let (plot, legend) = area.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
    let range = value_range(curves);
    let span = range.end - range.start;
    let magnitude = range.start.abs().max(range.end.abs());
    let scientific = !(1e-3..1e5).contains(&magnitude) || span < 1e-4 * magnitude;
    // Decimals for about three significant digits of the span.
    let decimals = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
    let tick = move |v: &f64| {
        if scientific {
            format!("{v:.2e}")
        } else {
            format!("{v:.decimals$}")
        }
    };
    let mut chart = ChartBuilder::on(&plot)
        .caption(caption, (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(t_range, range)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 20))
        .light_line_style(RGBColor(235, 235, 235))
        .y_label_formatter(&tick)
        .draw()?;
    for curve in curves {
        let style = curve.colour.stroke_width(2);
        if curve.dashed {
            chart.draw_series(DashedLineSeries::new(
                curve.points.iter().copied(),
                10,
                6,
                style,
            ))?;
        } else {
            chart.draw_series(LineSeries::new(curve.points.iter().copied(), style))?;
        }
    }
    let label_style = TextStyle::from((FONT, 18).into_font()).color(&BLACK);
    let rows = curves.len().max(1) as i32;
    let (_, height) = legend.dim_in_pixel();
    let step = ((height as i32 - 60) / rows).clamp(14, 26);
    for (i, curve) in curves.iter().enumerate() {
        let y = 50 + step * i as i32;
        let style = curve.colour.stroke_width(3);
        if curve.dashed {
            legend.draw(&PathElement::new(vec![(10, y), (20, y)], style))?;
            legend.draw(&PathElement::new(vec![(28, y), (38, y)], style))?;
        } else {
            legend.draw(&PathElement::new(vec![(10, y), (38, y)], style))?;
        }
        legend.draw_text(&curve.label, &label_style, (46, y - 9))?;
    }
    Ok(())
}
