"""The wheel ships type stubs that match the module (mypy's stubtest), and
the docstrings carry the formulas of the Rust docs."""

import pathlib
import subprocess
import sys

import dexhand


def test_the_installed_package_ships_its_stubs_and_py_typed():
    package = pathlib.Path(dexhand.__file__).parent
    assert (package / "_native.pyi").is_file()
    assert (package / "py.typed").is_file()


def test_stubtest_finds_the_stubs_equal_to_the_runtime():
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "dexhand"],
        capture_output=True,
        text=True,
        cwd=pathlib.Path(__file__).parent,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout


def test_docstrings_carry_the_formulas():
    assert "τ = M(q) q̈ + C(q, q̇) q̇ + G(q)" in dexhand.rnea.__doc__
    assert "Featherstone §7.3" in dexhand.aba.__doc__
    assert "LOCAL_WORLD_ALIGNED" in dexhand.compute_frame_jacobian.__doc__
    assert "½ q̇ᵀ M(q) q̇" in dexhand.kinetic_energy.__doc__
    assert "∂τ_c/∂q_c' = Σ r_j r_k ∂τ_j/∂θ_k" in dexhand.rnea_derivatives.__doc__
    assert "∂q̈/∂q = −M⁻¹ ∂τ/∂q" in dexhand.aba_derivatives.__doc__
    assert dexhand.rnea.__text_signature__ == "(model, q, qd, qdd)"
    assert "M(q) q̈ + C(q, q̇) q̇ + G(q) = τ + τ_passive" in dexhand.fmu.build.__doc__
    assert "τ = kp (q_ref − q) − kd q̇ + Σ Jᵀ F_d" in dexhand.fmu.build.__doc__
    assert "C(w) = (1 / (N_train m)) Σᵢ ‖y*(x*ᵢ; w) − t*ᵢ‖²" in dexhand.EmgNetwork.train.__doc__
    assert "x* = (x − min)/(max − min)" in dexhand.EmgNetwork.__doc__
