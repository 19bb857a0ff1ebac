//! The PNG of `dexhand control track` ([`plot_track`]): paper 002's
//! 10 000-pulse move, reference − position per law and payload.

use std::path::Path;

use hand_experiments::track::{TrackReport, DT};
use plotters::prelude::*;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, FONT};

/// Writes a 1200 × 700 PNG at `path`: the error r − p (pulses) of every
/// law and payload of the 10 000-pulse move over time, with a legend.
pub fn plot_track(path: &Path, r: &TrackReport) -> Result<()> {
    register_fonts()?;
    let err = |e: String| PlotError::new("track plot", path, e);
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
            (FONT, 24),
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
