//! The time series of `dexhand control hybrid` and its PNG: q_d (dashed)
//! vs q (solid) of four joints in the upper panel, |F_d| (dashed) vs the
//! wall contact force (solid) of every finger in the lower one, the hold
//! phase shaded.

use std::path::Path;

use hand_kinematics::Model;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, COLOURS, FONT};

use hand_experiments::hybrid::HybridSeries;

/// The joints drawn: thumb_j2, index_j2, middle_j3, little_j2 (by name;
/// the first four coordinates when the names are missing).
fn shown_joints(model: &Model) -> Vec<usize> {
    let names = ["thumb_j2", "index_j2", "middle_j3", "little_j2"];
    let found: Vec<usize> = names
        .iter()
        .filter_map(|n| model.coordinates().iter().position(|c| c.name == *n))
        .collect();
    if found.is_empty() {
        (0..model.nq().min(4)).collect()
    } else {
        found
    }
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// One curve of a panel: the measured series (solid, in the legend) and its
/// set-point (dashed, same colour).
struct Curve {
    label: String,
    measured: Vec<(f64, f64)>,
    desired: Vec<(f64, f64)>,
}

/// Axes of a panel over time, with the hold phase shaded.
struct Panel<'a> {
    caption: &'a str,
    y_desc: &'a str,
    t_end: f64,
    y_range: (f64, f64),
    hold: [f64; 2],
}

/// Draws `curves` on `area`: each measured series solid and labelled, its
/// set-point dashed in the same colour, the hold phase shaded.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel<'_>,
    curves: &[Curve],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (lo, hi) = panel.y_range;
    let mut chart = ChartBuilder::on(area)
        .caption(panel.caption, (FONT, 20))
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..panel.t_end, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(panel.y_desc)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(panel.hold[0], lo), (panel.hold[1], hi)],
        RGBColor(235, 235, 250).filled(),
    )))?;
    for (k, curve) in curves.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                curve.measured.iter().copied(),
                colour.stroke_width(2),
            ))?
            .label(curve.label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart.draw_series(DashedLineSeries::new(
            curve.desired.iter().copied(),
            6,
            4,
            colour.stroke_width(1),
        ))?;
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
}

/// Writes a 1400 × 1000 PNG at `path`.
pub fn plot_hybrid(
    path: &Path,
    title: &str,
    model: &Model,
    series: &HybridSeries,
    hold: [f64; 2],
) -> Result<()> {
    register_fonts()?;
    let err = |e: DrawingAreaErrorKind<_>| PlotError::new("hybrid plot", path, e);
    let deg = 180.0 / std::f64::consts::PI;
    let t_end = series.time.last().copied().unwrap_or(1.0).max(1e-3);
    let joints = shown_joints(model);
    let root = BitMapBackend::new(path, (1400, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (header, body) = root.split_vertically(60);
    let title_style = TextStyle::from((FONT, 26).into_font().style(FontStyle::Bold)).color(&BLACK);
    header
        .draw_text(title, &title_style, (30, 15))
        .map_err(err)?;
    let (upper, lower) = body.split_vertically(470);
    let (lo, hi) = range(joints.iter().flat_map(|&i| {
        series
            .q
            .iter()
            .chain(&series.q_desired)
            .map(move |q| deg * q[i])
    }));
    let column = |rows: &[Vec<f64>], i: usize, scale: f64| -> Vec<(f64, f64)> {
        series
            .time
            .iter()
            .zip(rows)
            .map(|(t, row)| (*t, scale * row[i]))
            .collect()
    };
    let joint_curves: Vec<Curve> = joints
        .iter()
        .map(|&i| Curve {
            label: model.coordinates()[i].name.clone(),
            measured: column(&series.q, i, deg),
            desired: column(&series.q_desired, i, deg),
        })
        .collect();
    let panel = Panel {
        caption: "q_d (dashed) and q (solid)",
        y_desc: "joint angle (deg)",
        t_end,
        y_range: (lo, hi),
        hold,
    };
    draw_panel(&upper, &panel, &joint_curves).map_err(err)?;

    let (_, f_hi) = range(
        series
            .desired
            .iter()
            .chain(&series.contact)
            .flat_map(|v| v.iter().copied()),
    );
    let force_curves: Vec<Curve> = model
        .fingers()
        .iter()
        .enumerate()
        .map(|(f, finger)| Curve {
            label: finger.name.clone(),
            measured: column(&series.contact, f, 1.0),
            desired: column(&series.desired, f, 1.0),
        })
        .collect();
    let panel = Panel {
        caption: "|F_d| (dashed) and wall contact force (solid)",
        y_desc: "fingertip force (N)",
        t_end,
        y_range: (0.0, f_hi.max(0.1)),
        hold,
    };
    draw_panel(&lower, &panel, &force_curves).map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
