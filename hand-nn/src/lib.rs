//! Neural estimators for dexterous hands: MLP trained by BFGS, RBF networks
//! with RPCL centres and ROLS weights, EMG features.
//!
//! Generic regression on nalgebra; depends on no other dexhand crate.

pub mod error;
pub mod scaling;

pub use error::{NnError, Result};
pub use scaling::MinMaxScaler;

// Modules and re-exports of the MLP / BFGS work.
// (mlp)
pub mod activation;
pub mod bfgs;
pub mod initialisation;
pub mod lbfgs;
pub mod line_search;
pub mod metrics;
pub mod mlp;
pub mod model_io;
pub mod mse_objective;
pub mod optimiser;
pub mod trained_mlp;
pub mod training;
pub use activation::Activation;
pub use bfgs::bfgs;
pub use initialisation::nguyen_widrow;
pub use lbfgs::lbfgs;
pub use line_search::{backtracking, LineSearchOptions, LineSearchOutcome};
pub use metrics::{mae, mse, prediction_accuracy_percent, r_squared, rmse};
pub use mlp::{Architecture, LayerSpec, Mlp, MlpWorkspace, MseObjective};
pub use model_io::{from_json, load_json, save_json, to_json, MODEL_FORMAT, MODEL_FORMAT_VERSION};
pub use optimiser::{
    EpochRecord, Objective, OptimOptions, OptimResult, StopCriteria, StopReason, Validation,
};
pub use trained_mlp::{ModelMetadata, PredictionWorkspace, TrainedMlp};
pub use training::{train, Optimiser, TrainerConfig, TrainingRecord, ValidationSplit};

// Modules and re-exports of the RBF / RPCL / ROLS and EMG work.
// (rbf)
pub mod emg;
pub mod emg_force;
pub mod experiments;
pub mod least_squares;
pub mod rbf;
pub mod rls;
pub mod rols;
pub mod rpcl;
pub use emg::synthetic::{
    generate as generate_synthetic_emg, generate_open_loop as generate_synthetic_emg_open_loop,
    Grasp, SyntheticConfig, SyntheticRecording,
};
pub use emg_force::{EmgForceModel, PipelineSettings};
pub use least_squares::{least_squares, weighted_least_squares};
pub use rbf::RbfNetwork;
pub use rls::Rls;
pub use rols::Rols;
pub use rpcl::{rpcl, RpclConfig, RpclResult};

/// The examples of the crate's README, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
