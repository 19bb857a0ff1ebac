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

// Modules and re-exports of the RBF / RPCL / ROLS and EMG work.
// (rbf)
