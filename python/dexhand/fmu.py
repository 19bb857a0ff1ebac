"""FMI export: ``dexhand.fmu.build(model, path, ..., interface=...)`` writes
the co-simulation, model-exchange or two-interface .fmu of a model with hand-fmu's packager, byte for byte the archive of
``dexhand fmu build`` with the same options and library (see
``build.__doc__``); without ``library=`` it packages the libhand_fmu.so
that cargo built with this package."""

from ._native import build_fmu as build

__all__ = ["build"]
