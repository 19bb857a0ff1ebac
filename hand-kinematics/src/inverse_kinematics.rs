//! Inverse kinematics: damped least squares with joint limits and several targets.
