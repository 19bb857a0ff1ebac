"""The exceptions dexhand raises: one hierarchy under :class:`Error`.

Each message is dexhand's own (the Rust error's text, or the input check's),
naming the argument or item at fault. The subclasses also derive from the
built-in exception a Python caller would expect (``ValueError`` for bad
values, ``TypeError`` for a wrong type, ``LookupError`` for unknown names).
"""


class Error(Exception):
    """Base of every exception raised by dexhand."""


class InputError(Error, ValueError):
    """An argument has a wrong value (shape, non-finite entry, parameter)."""


class ShapeError(InputError):
    """An array argument has the wrong number of dimensions or lengths."""


class NonFiniteError(InputError):
    """An array argument holds NaN or an infinity."""


class DtypeError(Error, TypeError):
    """An argument is not a numpy float64 array (or not the expected type)."""


class UnknownNameError(Error, LookupError):
    """A joint, frame or built-in model name (or a frame index) is unknown."""


class ModelError(Error):
    """A model file cannot be read or parsed, or describes no valid hand."""


class UnsupportedError(Error):
    """The algorithm does not apply to this model (e.g. ABA with couplings)."""


class SingularError(Error):
    """A matrix that must be invertible is not."""


class NotConvergedError(Error):
    """An iteration stopped at its pass limit before converging."""


class NoGraspError(Error):
    """The grasp planner found no force-closure grasp of the object."""


class BlewUpError(Error):
    """A grasp simulation blew up (a body's state not finite or too fast)."""


__all__ = [
    "Error",
    "InputError",
    "ShapeError",
    "NonFiniteError",
    "DtypeError",
    "UnknownNameError",
    "ModelError",
    "UnsupportedError",
    "SingularError",
    "NotConvergedError",
    "NoGraspError",
    "BlewUpError",
]
