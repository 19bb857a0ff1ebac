"""dexhand: kinematics and dynamics of dexterous robot hands, from Rust.

Models come from URDF files, D-H hand files or the built-in hands; the
algorithms take and return numpy float64 arrays and keep Pinocchio's names
(``rnea``, ``crba``, ``aba``, ``compute_frame_jacobian``, …). Every call goes
to the Rust crates hand-kinematics and hand-dynamics; ``dexhand.batch`` runs
them over many states at once; ``dexhand.fmu.build`` writes the FMI
co-simulation FMU of a model (hand-fmu), ``dexhand.EmgNetwork.train`` fits
hand-nn's BFGS-trained network to features and targets,
``dexhand.grasp`` and ``dexhand.grasp_plan`` run hand-sim's grasp protocols
and planner, and ``dexhand.sweep`` runs FMU parameter sweeps and grasp
trials.
"""

from . import batch, fmu, sweep
from ._errors import (
    BlewUpError,
    DtypeError,
    Error,
    InputError,
    ModelError,
    NoGraspError,
    NonFiniteError,
    NotConvergedError,
    ShapeError,
    SingularError,
    UnknownNameError,
    UnsupportedError,
)
from ._native import (
    EmgForceModel,
    EmgNetwork,
    Model,
    aba,
    aba_derivatives,
    builtin,
    collision_distances,
    compute_frame_jacobian,
    coriolis_matrix,
    crba,
    dexterity,
    finger_jacobian,
    forward_dynamics,
    forward_kinematics,
    frame_jacobian_time_variation,
    frame_placement,
    grasp,
    grasp_plan,
    gravity,
    inverse_kinematics,
    kinetic_energy,
    nonlinear_effects,
    potential_energy,
    rnea,
    rnea_derivatives,
    simulate,
)

__all__ = [
    "BlewUpError",
    "DtypeError",
    "EmgForceModel",
    "EmgNetwork",
    "Error",
    "InputError",
    "Model",
    "ModelError",
    "NoGraspError",
    "NonFiniteError",
    "NotConvergedError",
    "ShapeError",
    "SingularError",
    "UnknownNameError",
    "UnsupportedError",
    "aba",
    "aba_derivatives",
    "batch",
    "fmu",
    "sweep",
    "builtin",
    "collision_distances",
    "compute_frame_jacobian",
    "coriolis_matrix",
    "crba",
    "dexterity",
    "finger_jacobian",
    "forward_dynamics",
    "forward_kinematics",
    "frame_jacobian_time_variation",
    "frame_placement",
    "grasp",
    "grasp_plan",
    "gravity",
    "inverse_kinematics",
    "kinetic_energy",
    "nonlinear_effects",
    "potential_energy",
    "rnea",
    "rnea_derivatives",
    "simulate",
]
