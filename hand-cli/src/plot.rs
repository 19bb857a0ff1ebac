//! Workspace plots: the sampled fingertip positions of every finger, drawn as
//! three orthogonal projections (top x–y, side x–z, front y–z) in
//! millimetres, one colour per finger, with a legend.
//!
//! Text is drawn with plotters' `ab_glyph` backend from DejaVu Sans embedded
//! by the `dejavu` crate, so no system font or fontconfig is needed.

use std::path::Path;
use std::sync::OnceLock;

use hand_kinematics::FingerWorkspace;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::error::{CliError, CliResult};
use crate::plot_data::{ForceSeries, Outline};

/// The font family name under which the embedded DejaVu Sans is registered.
pub(crate) const FONT: &str = "sans-serif";

/// Finger colours (Tableau 10), cycled when a hand has more fingers.
pub(crate) const COLOURS: [RGBColor; 10] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Registers the embedded DejaVu Sans (regular and bold) with plotters once.
pub fn register_fonts() -> CliResult<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(CliError::Write {
            what: "plot".into(),
            path: "(font)".into(),
            source: "the embedded DejaVu Sans font could not be loaded".into(),
        })
    }
}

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

fn draw_error(path: &Path, e: impl std::error::Error + Send + Sync + 'static) -> CliError {
    CliError::Write {
        what: "workspace plot".into(),
        path: path.display().to_string(),
        source: e.into(),
    }
}

/// Writes a 1800 × 720 PNG at `path`: a title, a legend with one colour per
/// finger and three orthogonal projections of the fingertip clouds (mm),
/// over the grey outline of the palm when given.
pub fn plot_workspace(
    path: &Path,
    title: &str,
    clouds: &[FingerWorkspace],
    palm: Option<&Outline>,
) -> CliResult<()> {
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

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
type DrawResult =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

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

const MEASURED: RGBColor = RGBColor(0, 0, 0);
const PREDICTED: RGBColor = RGBColor(214, 39, 40);

/// Writes a 1600 × 900 PNG at `path`: a title; on the left one panel per
/// series (at most 4) with the measured (black) and predicted (red) force
/// against the test window index; on the right a scatter of predicted
/// against measured force of all series (one colour per series) with the
/// identity line.
pub fn plot_force_prediction(path: &Path, title: &str, series: &[ForceSeries]) -> CliResult<()> {
    register_fonts()?;
    let err = |e: DrawingAreaErrorKind<_>| CliError::Write {
        what: "force plot".into(),
        path: path.display().to_string(),
        source: e.into(),
    };
    let root = BitMapBackend::new(path, (1600, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (header, body) = root.split_vertically(60);
    let title_style = TextStyle::from((FONT, 28).into_font().style(FontStyle::Bold)).color(&BLACK);
    header
        .draw_text(title, &title_style, (30, 15))
        .map_err(err)?;
    let (left, right) = body.split_horizontally(1000);
    let shown = &series[..series.len().min(4)];
    let (lo, hi) = force_range(series);
    for (panel, s) in left.split_evenly((shown.len().max(1), 1)).iter().zip(shown) {
        draw_force_panel(panel, s, (lo, hi)).map_err(err)?;
    }
    draw_force_scatter(&right, series, (lo, hi)).map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Common force axis: the range of every measured and predicted value
/// with 5 % margin ([0, 1] when empty).
fn force_range(series: &[ForceSeries]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in series
        .iter()
        .flat_map(|s| s.measured.iter().chain(&s.predicted))
        .filter(|v| v.is_finite())
    {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if lo >= hi || !lo.is_finite() {
        return (0.0, 1.0);
    }
    let margin = 0.05 * (hi - lo);
    (lo - margin, hi + margin)
}

fn draw_force_panel(area: &Area<'_>, s: &ForceSeries, (lo, hi): (f64, f64)) -> DrawResult {
    let n = s.measured.len().max(2);
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!("{}: measured (black), predicted (red)", s.name),
            (FONT, 20),
        )
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..(n - 1) as f64, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("test window")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_desc("force (normalised)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (values, colour) in [(&s.measured, MEASURED), (&s.predicted, PREDICTED)] {
        chart.draw_series(LineSeries::new(
            values.iter().enumerate().map(|(i, v)| (i as f64, *v)),
            colour.stroke_width(2),
        ))?;
    }
    Ok(())
}

fn draw_force_scatter(area: &Area<'_>, series: &[ForceSeries], (lo, hi): (f64, f64)) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .caption("predicted vs measured", (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(lo..hi, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("measured force (normalised)")
        .y_desc("predicted force (normalised)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(lo, lo), (hi, hi)],
        RGBColor(120, 120, 120).stroke_width(2),
    ))?;
    for (i, s) in series.iter().enumerate() {
        let colour = COLOURS[(i + 1) % COLOURS.len()].mix(0.5);
        chart
            .draw_series(
                s.measured
                    .iter()
                    .zip(&s.predicted)
                    .map(|(m, p)| Circle::new((*m, *p), 2, colour.filled())),
            )?
            .label(s.name.clone())
            .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 16))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()?;
    Ok(())
}
