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
pub mod emg;
pub mod least_squares;
pub mod rbf;
pub mod rls;
pub mod rols;
pub mod rpcl;
pub use least_squares::{least_squares, weighted_least_squares};
pub use rbf::RbfNetwork;
pub use rls::Rls;
pub use rols::Rols;
pub use rpcl::{rpcl, RpclConfig, RpclResult};
