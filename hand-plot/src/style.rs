//! What every plot shares: the embedded DejaVu Sans registered as
//! [`FONT`], the series colours and the drawing area's types.
//!
//! Text is drawn with plotters' `ab_glyph` backend from DejaVu Sans embedded
//! by the `dejavu` crate, so no system font or fontconfig is needed.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::error::{PlotError, Result};

/// The font family name under which the embedded DejaVu Sans is registered.
pub const FONT: &str = "sans-serif";

/// Finger colours (Tableau 10), cycled when a hand has more fingers.
pub const COLOURS: [RGBColor; 10] = [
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
pub fn register_fonts() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FONT, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::new(
            "plot",
            "(font)",
            "the embedded DejaVu Sans font could not be loaded",
        ))
    }
}

/// A drawing area of a PNG.
pub(crate) type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// What drawing on an [`Area`] returns.
pub(crate) type DrawResult = std::result::Result<
    (),
    DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>,
>;
