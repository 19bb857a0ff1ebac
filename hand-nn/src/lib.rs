//! Neural estimators for dexterous hands: multilayer perceptrons trained by
//! BFGS or L-BFGS with early stopping, RBF networks with RPCL centres and
//! ROLS / RLS weights, EMG filters and features, and the EMG → fingertip
//! force model.
//!
//! Generic regression on nalgebra; depends on no other dexhand crate. An
//! [`Mlp`] maps inputs through its layers (each `y = f(W x + b)` with an
//! [`Activation`] f); [`train`] fits one to samples by minimising the mean
//! squared error ([`MseObjective`]) and returns a [`TrainedMlp`] that scales
//! its inputs and outputs. The EMG modules are [`emg`] (filters, features,
//! recordings, a synthetic generator, windowed data sets with force
//! targets, channel alignment, delay search, splits) and [`emg_force`] (the
//! EMG → force model); the evaluation protocols of paper 000 are in the
//! `hand-experiments` crate.
//!
//! ```
//! use hand_nn::{Activation, Architecture, LayerSpec, Mlp, MlpWorkspace};
//! // 2 inputs → 4 tanh neurons → 1 linear output.
//! let arch = Architecture::new(2, &[LayerSpec::new(4, Activation::Tanh)],
//!                              LayerSpec::new(1, Activation::Linear))?;
//! let params = nalgebra::DVector::from_element(arch.n_params(), 0.1);
//! let mlp = Mlp::new(arch.clone(), params)?;
//! let mut workspace = MlpWorkspace::new(&arch);
//! let y = mlp.forward(&[0.5, -0.5], &mut workspace)?[0];
//! assert!(y.is_finite());
//! # Ok::<(), hand_nn::NnError>(())
//! ```

#![warn(missing_docs)]

mod activation;
mod bfgs;
mod cpu_time;
pub mod emg;
pub mod emg_force;
mod error;
mod initialisation;
mod lbfgs;
mod least_squares;
mod line_search;
mod metrics;
mod mlp;
mod model_io;
mod mse_objective;
mod objective;
mod optimiser;
mod rbf;
mod rls;
mod rols;
mod rpcl;
mod scaling;
mod trained_mlp;
mod training;

pub use activation::Activation;
pub use bfgs::bfgs;
pub use cpu_time::thread_cpu_seconds;
pub use emg::synthetic::{
    generate as generate_synthetic_emg, generate_open_loop as generate_synthetic_emg_open_loop,
    Grasp, SyntheticConfig, SyntheticRecording,
};
pub use emg_force::{EmgForceModel, PipelineSettings};
pub use error::{NnError, Result};
pub use hand_check::{InputError, InputErrorSource};
pub use initialisation::nguyen_widrow;
pub use lbfgs::lbfgs;
pub use least_squares::{least_squares, weighted_least_squares};
pub use line_search::{backtracking, LineSearchOptions, LineSearchOutcome};
pub use metrics::{mae, mse, prediction_accuracy_percent, r_squared, rmse, Metrics};
pub use mlp::{Architecture, LayerSpec, Mlp, MlpWorkspace};
pub use model_io::{from_json, load_json, save_json, to_json, MODEL_FORMAT, MODEL_FORMAT_VERSION};
pub use mse_objective::MseObjective;
pub use objective::Objective;
pub use optimiser::{EpochRecord, OptimOptions, OptimResult, StopCriteria, StopReason, Validation};
pub use rbf::RbfNetwork;
pub use rls::Rls;
pub use rols::Rols;
pub use rpcl::{rpcl, RpclConfig, RpclResult};
pub use scaling::MinMaxScaler;
pub use trained_mlp::{ModelMetadata, PredictionWorkspace, TrainedMlp};
pub use training::{train, Optimiser, TrainerConfig, TrainingRecord, ValidationSplit};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
