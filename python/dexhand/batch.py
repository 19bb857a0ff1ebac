"""Batched evaluation: one call for N states, (N, nq) arrays in and out.

Each function evaluates the per-state algorithm of the same name on every
row, spread over rayon's threads with the GIL released (``RAYON_NUM_THREADS``
sets their number); each thread reuses one working buffer. ``rnea``, ``crba``
and ``aba`` evaluate four states at once in SIMD lanes
(``hand_dynamics::batch``, AVX2 where the processor has it) and equal the
per-state calls to rounding (1e-12 of the row's largest entry for τ and M,
1e-9 for q̈); the other functions equal them bit for bit.
"""

from ._native import (
    batch_aba as aba,
    batch_aba_derivatives as aba_derivatives,
    batch_crba as crba,
    batch_forward_dynamics as forward_dynamics,
    batch_gravity as gravity,
    batch_nonlinear_effects as nonlinear_effects,
    batch_rnea as rnea,
    batch_rnea_derivatives as rnea_derivatives,
)

__all__ = [
    "aba",
    "aba_derivatives",
    "crba",
    "forward_dynamics",
    "gravity",
    "nonlinear_effects",
    "rnea",
    "rnea_derivatives",
]
