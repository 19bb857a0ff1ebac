//! dexhand's errors as Python exceptions of the `dexhand.Error` hierarchy
//! (defined in `dexhand/_errors.py`), with dexhand's message.

use hand_dynamics::DynamicsError;
use hand_kinematics::{InputError, KinematicsError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

/// The exception classes of `dexhand._errors` that the bindings raise.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Base,
    Input,
    Shape,
    NonFinite,
    Dtype,
    UnknownName,
    Model,
    Unsupported,
    Singular,
    NotConverged,
    NoGrasp,
    BlewUp,
}

impl Kind {
    fn class_name(self) -> &'static str {
        match self {
            Kind::Base => "Error",
            Kind::Input => "InputError",
            Kind::Shape => "ShapeError",
            Kind::NonFinite => "NonFiniteError",
            Kind::Dtype => "DtypeError",
            Kind::UnknownName => "UnknownNameError",
            Kind::Model => "ModelError",
            Kind::Unsupported => "UnsupportedError",
            Kind::Singular => "SingularError",
            Kind::NotConverged => "NotConvergedError",
            Kind::NoGrasp => "NoGraspError",
            Kind::BlewUp => "BlewUpError",
        }
    }
}

/// The `dexhand._errors` module, imported once on the first error.
static ERRORS_MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// A Python exception of class `kind` carrying `message`.
pub fn error(kind: Kind, message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| {
        let module =
            ERRORS_MODULE.get_or_try_init(py, || py.import("dexhand._errors").map(|m| m.unbind()));
        let class = module.and_then(|m| {
            m.bind(py)
                .getattr(kind.class_name())
                .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from))
        });
        match class {
            Ok(class) => PyErr::from_type(class, message),
            // The package is broken (no _errors module): still say what failed.
            Err(import_error) => import_error,
        }
    })
}

/// The exception class for a bad argument of any dexhand crate.
pub fn input_kind(e: &InputError) -> Kind {
    match e {
        InputError::LengthMismatch { .. } => Kind::Shape,
        InputError::NotFinite { .. } => Kind::NonFinite,
        _ => Kind::Input,
    }
}

/// The exception class for a kinematics error.
fn kinematics_kind(e: &KinematicsError) -> Kind {
    match e {
        KinematicsError::Input(input) => input_kind(input),
        KinematicsError::UnknownJoint(_)
        | KinematicsError::UnknownFrame(_)
        | KinematicsError::FrameIndexOutOfRange { .. }
        | KinematicsError::UnknownModel { .. } => Kind::UnknownName,
        KinematicsError::Unsupported(_) => Kind::Unsupported,
        _ => Kind::Model,
    }
}

/// A kinematics error as a `dexhand.Error` subclass.
pub fn from_kinematics(e: KinematicsError) -> PyErr {
    error(kinematics_kind(&e), e.to_string())
}

/// A dynamics error as a `dexhand.Error` subclass.
pub fn from_dynamics(e: DynamicsError) -> PyErr {
    let kind = match &e {
        DynamicsError::Input(input) => input_kind(input),
        DynamicsError::Kinematics(k) => kinematics_kind(k),
        DynamicsError::Singular(_) => Kind::Singular,
        DynamicsError::Unsupported(_) => Kind::Unsupported,
        DynamicsError::NotConverged(_) => Kind::NotConverged,
        _ => Kind::Base,
    };
    error(kind, e.to_string())
}

/// Each loader warning (a mesh left out or repaired, an inertia no rigid
/// body has) as a Python `UserWarning`.
pub fn warn_user<'a>(
    py: Python<'_>,
    warnings: impl IntoIterator<Item = &'a String>,
) -> PyResult<()> {
    for warning in warnings {
        PyErr::warn(
            py,
            &py.get_type::<pyo3::exceptions::PyUserWarning>(),
            &std::ffi::CString::new(warning.as_str())?,
            1,
        )?;
    }
    Ok(())
}
