//! PNG plots of dexhand's results, each a function that draws one kind of
//! result to a PNG file (the `dexhand` commands' `--png FILE`):
//!
//! - [`plot_workspace`]: sampled fingertip workspaces in three orthogonal
//!   projections over the palm's [`Outline`];
//! - [`plot_trajectory`]: a simulated `hand_dynamics::Trajectory`, q(t)
//!   and the energies;
//! - [`plot_force_prediction`]: EMG → force predictions ([`ForceSeries`])
//!   against the measured force;
//! - [`plot_grasp`]: a simulated grasp's contact status and per-finger
//!   normal forces (`hand_sim::grasp::GraspOutcome`);
//! - [`plot_current_grasp`], [`plot_hybrid`], [`plot_track`]: the papers'
//!   experiments of `hand_experiments`.
//!
//! Text is drawn from DejaVu Sans embedded by the `dejavu` crate (no
//! system font needed). The drawing functions need the `png` feature (on
//! by default); without it only [`Outline`] and [`ForceSeries`] are built.
#![warn(missing_docs)]

mod error;
mod plot_data;

#[cfg(feature = "png")]
mod current_grasp;
#[cfg(feature = "png")]
mod force_prediction;
#[cfg(feature = "png")]
mod grasp;
#[cfg(feature = "png")]
mod hybrid;
#[cfg(feature = "png")]
mod style;
#[cfg(feature = "png")]
mod track;
#[cfg(feature = "png")]
mod trajectory;
#[cfg(feature = "png")]
mod workspace;

pub use error::{PlotError, Result};
pub use plot_data::{ForceSeries, Outline};

#[cfg(feature = "png")]
pub use current_grasp::plot_current_grasp;
#[cfg(feature = "png")]
pub use force_prediction::plot_force_prediction;
#[cfg(feature = "png")]
pub use grasp::plot_grasp;
#[cfg(feature = "png")]
pub use hybrid::plot_hybrid;
#[cfg(feature = "png")]
pub use style::{register_fonts, COLOURS, FONT};
#[cfg(feature = "png")]
pub use track::plot_track;
#[cfg(feature = "png")]
pub use trajectory::plot_trajectory;
#[cfg(feature = "png")]
pub use workspace::plot_workspace;

/// The examples of the crate's README, compiled as doctests.
#[doc = include_str!("../README.md")]
#[cfg(all(doctest, feature = "png"))]
pub struct ReadmeDoctests;
