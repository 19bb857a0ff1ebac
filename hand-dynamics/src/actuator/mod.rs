//! Actuator models: the DC motor with gearbox ([`DcMotor`]), least-squares
//! polynomial fits ([`fit_polynomial`]) and the current-feedback calibration
//! of a finger ([`CurrentCalibration`]).

pub mod current_calibration;
pub mod dc_motor;
pub mod polynomial_fit;

pub use current_calibration::{CalibrationFit, CurrentCalibration};
pub use dc_motor::{DcMotor, DcMotorParameters, PowerBalance};
pub use polynomial_fit::{fit_polynomial, Polynomial, PolynomialFit};
