//! EMG force prediction plots ([`plot_force_prediction`]): measured and
//! predicted force per test recording, and predicted against measured.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, Area, DrawResult, COLOURS, FONT};
use crate::ForceSeries;

const MEASURED: RGBColor = RGBColor(0, 0, 0);
const PREDICTED: RGBColor = RGBColor(214, 39, 40);

/// Writes a 1600 × 900 PNG at `path`: a title; on the left one panel per
/// series (at most 4) with the measured (black) and predicted (red) force
/// against the test window index; on the right a scatter of predicted
/// against measured force of all series (one colour per series) with the
/// identity line.
pub fn plot_force_prediction(path: &Path, title: &str, series: &[ForceSeries]) -> Result<()> {
    register_fonts()?;
    let err = |e: DrawingAreaErrorKind<_>| PlotError::new("force plot", path, e);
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
