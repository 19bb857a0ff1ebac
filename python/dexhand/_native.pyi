# Type stubs of the native module dexhand._native (python/src/*.rs).
# mypy's stubtest checks them against the built module in the tests.
import os
from typing import Any, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

_Array = npt.NDArray[np.float64]
_Frame = Union[str, int]

__all__ = [
    "EmgForceModel",
    "EmgNetwork",
    "Model",
    "_grasp_trials",
    "_rust_seconds_per_state",
    "aba",
    "aba_derivatives",
    "batch_aba",
    "batch_aba_derivatives",
    "batch_crba",
    "batch_forward_dynamics",
    "batch_gravity",
    "batch_nonlinear_effects",
    "batch_rnea",
    "batch_rnea_derivatives",
    "build_fmu",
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

@final
class Model:
    """A hand model: joints in topological order, nq independent coordinates
    q (θ = ratio·q + offset through the couplings), named frames and fingers."""

    @staticmethod
    def from_urdf(path: Union[str, os.PathLike[str]]) -> Model: ...
    @staticmethod
    def from_hand_file(path: Union[str, os.PathLike[str]]) -> Model: ...
    @property
    def name(self) -> str: ...
    @property
    def nq(self) -> int: ...
    @property
    def nj(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def coordinate_names(self) -> list[str]: ...
    @property
    def lower_limits(self) -> _Array: ...
    @property
    def upper_limits(self) -> _Array: ...
    @property
    def velocity_limits(self) -> _Array: ...
    @property
    def effort_limits(self) -> _Array: ...
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def fingers(self) -> list[str]: ...
    @property
    def tip_frames(self) -> list[str]: ...
    @property
    def gravity(self) -> _Array: ...
    def frame_index(self, name: str) -> int: ...
    def neutral(self) -> _Array: ...
    def random_configuration(self, rng: Union[int, np.random.Generator]) -> _Array: ...

@final
class EmgForceModel:
    """A trained EMG → grip-force network with its input pipeline."""

    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> EmgForceModel: ...
    @staticmethod
    def from_json(text: str) -> EmgForceModel: ...
    def save(self, path: Union[str, os.PathLike[str]]) -> None: ...
    def to_json(self) -> str: ...
    def predict(
        self, emg: _Array, sample_rate_hz: float = 200.0, calibration: Optional[_Array] = None
    ) -> dict[str, Union[list[int], _Array, int]]: ...

def builtin(name: str) -> Model: ...
def forward_kinematics(model: Model, q: _Array) -> _Array: ...
def frame_placement(model: Model, q: _Array, frame: _Frame) -> _Array: ...
def compute_frame_jacobian(model: Model, q: _Array, frame: _Frame) -> _Array: ...
def frame_jacobian_time_variation(model: Model, q: _Array, qd: _Array, frame: _Frame) -> _Array: ...
def rnea(model: Model, q: _Array, qd: _Array, qdd: _Array) -> _Array: ...
def crba(model: Model, q: _Array) -> _Array: ...
def aba(model: Model, q: _Array, qd: _Array, tau: _Array) -> _Array: ...
def forward_dynamics(model: Model, q: _Array, qd: _Array, tau: _Array) -> _Array: ...
def coriolis_matrix(model: Model, q: _Array, qd: _Array) -> _Array: ...
def gravity(model: Model, q: _Array) -> _Array: ...
def nonlinear_effects(model: Model, q: _Array, qd: _Array) -> _Array: ...
def rnea_derivatives(
    model: Model, q: _Array, qd: _Array, qdd: _Array
) -> Tuple[_Array, _Array]: ...
def aba_derivatives(
    model: Model, q: _Array, qd: _Array, tau: _Array
) -> Tuple[_Array, _Array, _Array]: ...
def kinetic_energy(model: Model, q: _Array, qd: _Array) -> float: ...
def potential_energy(model: Model, q: _Array) -> float: ...
def inverse_kinematics(
    model: Model,
    q0: _Array,
    targets: Sequence[Tuple[_Frame, _Array]],
    weights: Optional[_Array] = None,
    max_iterations: int = 100,
    position_tolerance: float = 1e-9,
    orientation_tolerance: float = 1e-8,
    orientation_weight: float = 0.05,
) -> Tuple[_Array, dict[str, Union[bool, int, float]]]: ...
def finger_jacobian(model: Model, q: _Array, finger: Union[str, int], full: bool = False) -> _Array: ...
def dexterity(
    model: Model, q: _Array, finger: Union[str, int], full: bool = False
) -> dict[str, Union[_Array, float]]: ...
def collision_distances(
    model: Model, q: _Array, tolerance: float = 5e-4
) -> dict[str, Union[list[str], npt.NDArray[np.float64], npt.NDArray[np.bool_]]]: ...
@final
class EmgNetwork:
    """A feed-forward network on min–max scaled features (hand_nn::TrainedMlp)."""

    @staticmethod
    def train(
        features: _Array,
        targets: _Array,
        *,
        hidden: Union[int, Sequence[int], None] = None,
        activation: Optional[str] = None,
        output_activation: Optional[str] = None,
        seed: Optional[int] = None,
        max_epochs: Optional[int] = None,
        goal: Optional[float] = None,
        min_grad: Optional[float] = None,
        max_fail: Optional[int] = None,
        validation: Optional[str] = None,
        validation_fraction: Optional[float] = None,
        optimiser: Optional[str] = None,
        memory: Optional[int] = None,
    ) -> Tuple[EmgNetwork, dict[str, Any]]: ...
    @staticmethod
    def load(path: Union[str, os.PathLike[str]]) -> EmgNetwork: ...
    @staticmethod
    def from_json(text: str) -> EmgNetwork: ...
    def save(self, path: Union[str, os.PathLike[str]]) -> None: ...
    def to_json(self) -> str: ...
    def predict(self, features: _Array) -> _Array: ...
    @property
    def inputs(self) -> int: ...
    @property
    def outputs(self) -> int: ...

def build_fmu(
    model: Model,
    path: Union[str, os.PathLike[str]],
    *,
    fmi_version: int = 2,
    controller: str = "none",
    integrator: str = "implicit",
    step: Optional[float] = None,
    kp: Optional[float] = None,
    kd: Optional[float] = None,
    stop_time: Optional[float] = None,
    library: Union[str, os.PathLike[str], None] = None,
    allow_unstable_step: bool = False,
    interface: str = "co_simulation",
) -> dict[str, Any]: ...
def simulate(
    model: Model,
    duration: float,
    dt: float = 1e-3,
    q0: Optional[_Array] = None,
    target: Optional[_Array] = None,
    controller: str = "pd",
    kp: Optional[float] = None,
    kd: Optional[float] = None,
    ki: float = 0.0,
    omega: float = 20.0,
    gravity_compensation: bool = False,
    integrator: str = "implicit",
) -> dict[str, _Array]: ...
def batch_rnea(model: Model, q: _Array, qd: _Array, qdd: _Array) -> _Array: ...
def batch_crba(model: Model, q: _Array) -> _Array: ...
def batch_aba(model: Model, q: _Array, qd: _Array, tau: _Array) -> _Array: ...
def batch_forward_dynamics(model: Model, q: _Array, qd: _Array, tau: _Array) -> _Array: ...
def batch_gravity(model: Model, q: _Array) -> _Array: ...
def batch_nonlinear_effects(model: Model, q: _Array, qd: _Array) -> _Array: ...
def batch_rnea_derivatives(
    model: Model, q: _Array, qd: _Array, qdd: _Array
) -> Tuple[_Array, _Array]: ...
def batch_aba_derivatives(
    model: Model, q: _Array, qd: _Array, tau: _Array
) -> Tuple[_Array, _Array, _Array]: ...
def _rust_seconds_per_state(
    model: Model, algorithm: str, q: _Array, qd: _Array, x: _Array, repeats: int
) -> float: ...
def grasp(
    model: Union[Model, str, os.PathLike[str]],
    object: str,
    *,
    controller: str = "pd",
    protocol: str = "palm-up",
    plan: bool = False,
    kp: float = 1.0,
    kd: float = 0.01,
    dt: float = 1e-3,
    target_force: float = 1.0,
    close_duration: Optional[float] = None,
    push_duration: float = 2.0,
    record_every: int = 10,
    trial: Optional[int] = None,
    seed: int = 0,
    strict_meshes: bool = False,
) -> dict[str, Any]: ...
def grasp_plan(
    model: Union[Model, str, os.PathLike[str]],
    object: str,
    n: int = 5,
    *,
    seed: int = 0,
    strict_meshes: bool = False,
) -> dict[str, Any]: ...
def _grasp_trials(
    model: Union[Model, str, os.PathLike[str]],
    object: str,
    trials: Sequence[int],
    *,
    controller: str = "pd",
    protocol: str = "palm-up",
    plan: bool = False,
    kp: float = 1.0,
    kd: float = 0.01,
    dt: float = 1e-3,
    target_force: float = 1.0,
    close_duration: Optional[float] = None,
    push_duration: float = 2.0,
    seed: int = 0,
    strict_meshes: bool = False,
) -> list[dict[str, Any]]: ...
