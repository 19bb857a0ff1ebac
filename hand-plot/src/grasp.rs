//! The PNG of `dexhand grasp`: the object's contact status over time (0
//! none, 1 one finger, 2 several fingers; paper 000's white, yellow,
//! green) in the upper panel, the normal force of each finger and of the
//! palm on the object (N) in the lower one, with the phases (close, hold,
//! the six pushes) marked. Text uses the embedded DejaVu Sans of
//! [`crate::style`].

use std::path::Path;

use hand_sim::grasp::GraspOutcome;
use hand_sim::ContactStatus;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::error::{PlotError, Result};
use crate::style::{register_fonts, COLOURS, FONT};

/// Draws `outcome` to the PNG `path`.
pub fn plot_grasp(path: &Path, outcome: &GraspOutcome) -> Result<()> {
    register_fonts()?;
    let err = |e: DrawingAreaErrorKind<_>| PlotError::new("grasp plot", path, e);
    let root = BitMapBackend::new(path, (1400, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (header, body) = root.split_vertically(60);
    let title = format!(
        "{} grasping {}: {}",
        outcome.model,
        outcome.object,
        if outcome.held { "held" } else { "not held" }
    );
    let title_style = TextStyle::from((FONT, 28).into_font().style(FontStyle::Bold)).color(&BLACK);
    header
        .draw_text(&title, &title_style, (30, 15))
        .map_err(err)?;
    let (upper, lower) = body.split_vertically(280);
    let samples = &outcome.samples;
    let end = samples.last().map_or(1.0, |s| s.time.max(1e-3));

    let mut status = ChartBuilder::on(&upper)
        .caption(
            "contact status (0 none, 1 one finger, 2 several)",
            (FONT, 20),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..end, -0.2..2.2)
        .map_err(err)?;
    status
        .configure_mesh()
        .x_desc("t (s)")
        .y_labels(3)
        .label_style((FONT, 14))
        .draw()
        .map_err(err)?;
    let level = |s: ContactStatus| match s {
        ContactStatus::None => 0.0,
        ContactStatus::OneFinger => 1.0,
        ContactStatus::SeveralFingers => 2.0,
    };
    status
        .draw_series(LineSeries::new(
            samples.iter().map(|s| (s.time, level(s.status))),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?;

    let top = samples
        .iter()
        .flat_map(|s| s.finger_forces.iter().chain(std::iter::once(&s.palm_force)))
        .cloned()
        .filter(|f| f.is_finite())
        .fold(1e-3, f64::max);
    let mut forces = ChartBuilder::on(&lower)
        .caption("normal force on the object (N)", (FONT, 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..end, 0.0..1.05 * top)
        .map_err(err)?;
    forces
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("N")
        .label_style((FONT, 14))
        .draw()
        .map_err(err)?;
    for (f, name) in outcome.fingers.iter().enumerate() {
        let colour = COLOURS[f % COLOURS.len()];
        forces
            .draw_series(LineSeries::new(
                samples.iter().map(|s| (s.time, s.finger_forces[f])),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    forces
        .draw_series(LineSeries::new(
            samples.iter().map(|s| (s.time, s.palm_force)),
            BLACK.stroke_width(1),
        ))
        .map_err(err)?
        .label("palm")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    forces
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FONT, 14))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
