//! What the PNG plots draw, built whether or not dexhand is built with the
//! `plot` feature (the JSON and text outputs use it too), and
//! `draw_png!`, which draws a PNG only with that feature.

use nalgebra::Point3;

/// An axis-aligned box drawn under the clouds (the palm), world frame, metres.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(
    not(feature = "plot"),
    allow(dead_code, reason = "drawn by the PNG only")
)]
pub struct Outline {
    /// Lowest corner.
    pub min: Point3<f64>,
    /// Highest corner.
    pub max: Point3<f64>,
}

/// Measured and predicted force of one test recording, one value per
/// feature window.
#[derive(Debug, Clone)]
#[cfg_attr(
    not(feature = "plot"),
    allow(dead_code, reason = "drawn by the PNG only")
)]
pub struct ForceSeries {
    /// Recording or grasp name.
    pub name: String,
    /// Measured (normalised) force.
    pub measured: Vec<f64>,
    /// Predicted (normalised) force.
    pub predicted: Vec<f64>,
}

/// `draw_png!(path, draw, args…)`: `draw(path, args…)` (a plotting
/// function returning `CliResult<()>`) when dexhand is built with the
/// `plot` feature; without it, an error naming the PNG `path` that cannot
/// be written (the arguments are still evaluated).
macro_rules! draw_png {
    ($path:expr, $draw:path $(, $arg:expr)* $(,)?) => {{
        #[cfg(feature = "plot")]
        let drawn: $crate::error::CliResult<()> = $draw($path $(, $arg)*);
        #[cfg(not(feature = "plot"))]
        let drawn: $crate::error::CliResult<()> = {
            let _ = ($(&$arg,)*);
            Err($crate::error::CliError::Write {
                what: "plot".into(),
                path: std::path::Path::display($path).to_string(),
                source: "this dexhand is built without the `plot` feature".into(),
            })
        };
        drawn
    }};
}
