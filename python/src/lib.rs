//! The native module `dexhand._native` of the Python package `dexhand`:
//! thin PyO3 bindings over hand-kinematics, hand-dynamics, hand-control,
//! hand-fmu, hand-nn and hand-sim. Every
//! algorithm is the Rust crates' own; this crate checks the numpy
//! arguments, calls it and hands back numpy arrays.

mod algorithms;
mod arrays;
mod batch;
mod collision;
mod emg;
mod errors;
mod fmu;
mod grasp;
mod kinematics_tools;
mod model;
mod simulate;

use pyo3::prelude::*;

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<model::PyModel>()?;
    module.add_class::<emg::PyEmgForceModel>()?;
    module.add_class::<emg::PyEmgNetwork>()?;
    module.add_function(wrap_pyfunction!(fmu::build_fmu, module)?)?;
    module.add_function(wrap_pyfunction!(model::builtin, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::forward_kinematics, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::frame_placement, module)?)?;
    module.add_function(wrap_pyfunction!(
        algorithms::compute_frame_jacobian,
        module
    )?)?;
    module.add_function(wrap_pyfunction!(
        algorithms::frame_jacobian_time_variation,
        module
    )?)?;
    module.add_function(wrap_pyfunction!(algorithms::rnea, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::crba, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::aba, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::forward_dynamics, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::coriolis_matrix, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::rnea_derivatives, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::aba_derivatives, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::gravity, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::nonlinear_effects, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::kinetic_energy, module)?)?;
    module.add_function(wrap_pyfunction!(algorithms::potential_energy, module)?)?;
    module.add_function(wrap_pyfunction!(
        kinematics_tools::inverse_kinematics,
        module
    )?)?;
    module.add_function(wrap_pyfunction!(
        kinematics_tools::finger_jacobian_at,
        module
    )?)?;
    module.add_function(wrap_pyfunction!(kinematics_tools::dexterity, module)?)?;
    module.add_function(wrap_pyfunction!(collision::collision_distances, module)?)?;
    module.add_function(wrap_pyfunction!(simulate::simulate, module)?)?;
    module.add_function(wrap_pyfunction!(grasp::grasp, module)?)?;
    module.add_function(wrap_pyfunction!(grasp::grasp_plan, module)?)?;
    module.add_function(wrap_pyfunction!(grasp::_grasp_trials, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_rnea, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_crba, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_aba, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_forward_dynamics, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_gravity, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_nonlinear_effects, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_rnea_derivatives, module)?)?;
    module.add_function(wrap_pyfunction!(batch::batch_aba_derivatives, module)?)?;
    module.add_function(wrap_pyfunction!(batch::_rust_seconds_per_state, module)?)?;
    Ok(())
}
