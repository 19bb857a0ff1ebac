//! `draw_png!`, which draws a PNG only when dexhand is built with the
//! `plot` feature.

/// `draw_png!(path, draw, args…)`: `draw(path, args…)` (a plotting
/// function of `hand_plot`) when dexhand is built with the
/// `plot` feature; without it, an error naming the PNG `path` that cannot
/// be written (the arguments are still evaluated).
macro_rules! draw_png {
    ($path:expr, $draw:path $(, $arg:expr)* $(,)?) => {{
        #[cfg(feature = "plot")]
        let drawn: $crate::error::CliResult<()> =
            $draw($path $(, $arg)*).map_err($crate::error::CliError::from);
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
