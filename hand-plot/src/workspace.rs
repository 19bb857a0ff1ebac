//! Workspace plots ([`plot_workspace`]): the sampled fingertip positions of
//! every finger, drawn as three orthogonal projections (top x–y, side x–z,
//! front y–z) in millimetres, one colour per finger, with a legend.

use std::path::Path;

use hand_kinematics::FingerWorkspace;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, Area, DrawResult, COLOURS, FONT};
use crate::Outline;

/// A view: which world axes go horizontally and vertically.
struct View {
    title: &'static str,
    axes: (usize, usize),
    labels: (&'static str, &'static str),
}

const VIEWS: [View; 3] = [
    View {
        title: "top view (x–y)",
        axes: (0, 1),
        labels: ("x (mm)", "y (mm)"),
    },
    View {
        title: "side view (x–z)",
        axes: (0, 2),
        labels: ("x (mm)", "z (mm)"),
    },
    View {
        title: "front view (y–z)",
        axes: (1, 2),
        labels: ("y (mm)", "z (mm)"),
    },
];

/// Common axis ranges (mm) of the two axes of a view: both spans equal to
/// the larger one plus 5 % margin, so that millimetres are square.
fn view_ranges(
    clouds: &[FingerWorkspace],
    palm: Option<&Outline>,
    (a, b): (usize, usize),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let corners = palm.into_iter().flat_map(|o| [&o.min, &o.max]);
    for p in clouds.iter().flat_map(|c| &c.points).chain(corners) {
        for (k, axis) in [a, b].into_iter().enumerate() {
            lo[k] = lo[k].min(1e3 * p[axis]);
            hi[k] = hi[k].max(1e3 * p[axis]);
        }
    }
    if !lo[0].is_finite() {
        return (-1.0..1.0, -1.0..1.0);
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0) * 1.05;
    let range = |k: usize| {
        let mid = 0.5 * (lo[k] + hi[k]);
        (mid - 0.5 * span)..(mid + 0.5 * span)
    };
    (range(0), range(1))
}

fn draw_error(path: &Path, e: impl std::error::Error + Send + Sync + 'static) -> PlotError {
    PlotError::new("workspace plot", path, e)
}

/// Writes a 1800 × 720 PNG at `path`: a title, a legend with one colour per
/// finger and three orthogonal projections of the fingertip clouds (mm),
/// over the grey outline of the palm when given.
pub fn plot_workspace(
    path: &Path,
    title: &str,
    clouds: &[FingerWorkspace],
    palm: Option<&Outline>,
) -> Result<()> {
    register_fonts()?;
    let root = BitMapBackend::new(path, (1800, 720)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
    let (header, body) = root.split_vertically(80);
    draw_header(&header, title, clouds, palm.is_some()).map_err(|e| draw_error(path, e))?;
    for (panel, view) in body.split_evenly((1, 3)).iter().zip(&VIEWS) {
        draw_view(panel, view, clouds, palm).map_err(|e| draw_error(path, e))?;
    }
    root.present().map_err(|e| draw_error(path, e))?;
    Ok(())
}

const PALM_FILL: RGBColor = RGBColor(225, 225, 225);
const PALM_EDGE: RGBColor = RGBColor(120, 120, 120);

fn draw_header(
    area: &Area<'_>,
    title: &str,
    clouds: &[FingerWorkspace],
    with_palm: bool,
) -> DrawResult {
    let title_style = TextStyle::from((FONT, 30).into_font().style(FontStyle::Bold)).color(&BLACK);
    area.draw_text(title, &title_style, (30, 10))?;
    let label_style = TextStyle::from((FONT, 22).into_font()).color(&BLACK);
    let mut x = 30;
    for (i, cloud) in clouds.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        area.draw(&Rectangle::new([(x, 52), (x + 18, 70)], colour.filled()))?;
        let text = format!("{} ({} samples)", cloud.name, cloud.points.len());
        area.draw_text(&text, &label_style, (x + 26, 49))?;
        x += 40 + 12 * text.chars().count() as i32;
    }
    if with_palm {
        area.draw(&Rectangle::new([(x, 52), (x + 18, 70)], PALM_FILL.filled()))?;
        area.draw(&Rectangle::new([(x, 52), (x + 18, 70)], PALM_EDGE))?;
        area.draw_text("palm", &label_style, (x + 26, 49))?;
    }
    Ok(())
}

fn draw_view(
    area: &Area<'_>,
    view: &View,
    clouds: &[FingerWorkspace],
    palm: Option<&Outline>,
) -> DrawResult {
    let (xr, yr) = view_ranges(clouds, palm, view.axes);
    let mut chart = ChartBuilder::on(area)
        .caption(view.title, (FONT, 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(xr, yr)?;
    chart
        .configure_mesh()
        .x_desc(view.labels.0)
        .y_desc(view.labels.1)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 20))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()?;
    let (a, b) = view.axes;
    if let Some(o) = palm {
        let corners = [
            (1e3 * o.min[a], 1e3 * o.min[b]),
            (1e3 * o.max[a], 1e3 * o.max[b]),
        ];
        chart.draw_series([
            Rectangle::new(corners, PALM_FILL.filled()),
            Rectangle::new(corners, PALM_EDGE.stroke_width(2)),
        ])?;
    }
    for (i, cloud) in clouds.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()].mix(0.45);
        chart.draw_series(
            cloud
                .points
                .iter()
                .map(|p| Circle::new((1e3 * p[a], 1e3 * p[b]), 2, colour.filled())),
        )?;
    }
    Ok(())
}
