//! The PNG of `dexhand control current-grasp`: motor current (true,
//! measured, target C*), object force (true, F_d) and drive angle (true,
//! ω(C)·T_d estimate) against time, the phase changes marked by vertical
//! lines. Text uses the embedded DejaVu Sans of [`crate::style`].

use std::path::Path;

use hand_experiments::current_grasp::{CurrentGraspReport, CurrentGraspSample, CurrentGraspTrace};
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, Area, DrawResult, COLOURS, FONT};

struct Curve {
    label: &'static str,
    colour: RGBColor,
    points: Vec<(f64, f64)>,
}

fn range(curves: &[Curve]) -> std::ops::Range<f64> {
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| &c.points)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    if !(lo.is_finite() && hi.is_finite()) || hi - lo < 1e-9 {
        return (lo.min(0.0) - 1.0)..(hi.max(0.0) + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad)..(hi + pad)
}

/// Writes a 1400 × 1200 PNG of the run at `path`.
pub fn plot_current_grasp(
    path: &Path,
    title: &str,
    run: &CurrentGraspTrace,
    report: &CurrentGraspReport,
) -> Result<()> {
    register_fonts()?;
    let series = |f: &dyn Fn(&CurrentGraspSample) -> f64| {
        run.samples
            .iter()
            .map(|s| (s.time, f(s)))
            .collect::<Vec<_>>()
    };
    let end = run.samples.last().map_or(1.0, |s| s.time).max(1e-6);
    let target_current = report.target_current_ma;
    let currents = vec![
        Curve {
            label: "measured (sensor)",
            colour: RGBColor(170, 170, 170),
            points: series(&|s| 1e3 * s.measured_current),
        },
        Curve {
            label: "true",
            colour: COLOURS[1],
            points: series(&|s| 1e3 * s.current),
        },
        Curve {
            label: "target C*",
            colour: COLOURS[0],
            points: vec![(0.0, target_current), (end, target_current)],
        },
    ];
    let forces = vec![
        Curve {
            label: "object force",
            colour: COLOURS[1],
            points: series(&|s| s.force),
        },
        Curve {
            label: "target F_d",
            colour: COLOURS[0],
            points: vec![(0.0, report.target_force), (end, report.target_force)],
        },
    ];
    let angles = vec![
        Curve {
            label: "true travel",
            colour: COLOURS[1],
            points: series(&|s| s.angle.to_degrees()),
        },
        Curve {
            label: "ω(C)·T_d estimate",
            colour: COLOURS[2],
            points: series(&|s| s.estimated_angle.to_degrees()),
        },
    ];
    let marks: Vec<(f64, &str)> = [
        (report.phase_times.contact, "contact"),
        (report.phase_times.holding, "holding"),
        (report.phase_times.releasing, "releasing"),
    ]
    .into_iter()
    .filter_map(|(t, label)| t.map(|t| (t, label)))
    .collect();
    let root = BitMapBackend::new(path, (1400, 1200)).into_drawing_area();
    let draw = || -> DrawResult {
        root.fill(&WHITE)?;
        let (header, body) = root.split_vertically(60);
        let style = TextStyle::from((FONT, 26).into_font().style(FontStyle::Bold)).color(&BLACK);
        header.draw_text(title, &style, (30, 15))?;
        let panels = body.split_evenly((3, 1));
        draw_panel(
            &panels[0],
            "motor current",
            "current (mA)",
            end,
            &currents,
            &marks,
        )?;
        draw_panel(
            &panels[1],
            "fingertip force",
            "force (N)",
            end,
            &forces,
            &marks,
        )?;
        draw_panel(
            &panels[2],
            "drive joint angle",
            "angle (deg)",
            end,
            &angles,
            &marks,
        )?;
        root.present()
    };
    draw().map_err(|e| PlotError::new("current-grasp plot", path, e))
}

fn draw_panel(
    area: &Area<'_>,
    caption: &str,
    y_label: &str,
    end: f64,
    curves: &[Curve],
    marks: &[(f64, &str)],
) -> DrawResult {
    let (width, _) = area.dim_in_pixel();
    let (plot, legend) = area.split_horizontally(width.saturating_sub(260));
    let y = range(curves);
    let mut chart = ChartBuilder::on(&plot)
        .caption(caption, (FONT, 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..end, y.clone())?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc(y_label)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (t, label) in marks {
        let grey = RGBColor(120, 120, 120);
        chart.draw_series(DashedLineSeries::new(
            [(*t, y.start), (*t, y.end)],
            6,
            4,
            grey.stroke_width(1),
        ))?;
        chart.draw_series(std::iter::once(Text::new(
            label.to_string(),
            (*t, y.end),
            TextStyle::from((FONT, 15).into_font()).color(&grey),
        )))?;
    }
    for curve in curves {
        chart.draw_series(LineSeries::new(
            curve.points.iter().copied(),
            curve.colour.stroke_width(2),
        ))?;
    }
    let label_style = TextStyle::from((FONT, 17).into_font()).color(&BLACK);
    for (i, curve) in curves.iter().enumerate() {
        let y = 50 + 26 * i as i32;
        legend.draw(&PathElement::new(
            vec![(10, y), (50, y)],
            curve.colour.stroke_width(3),
        ))?;
        legend.draw_text(curve.label, &label_style, (60, y - 9))?;
    }
    Ok(())
}
