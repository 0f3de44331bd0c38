"""Generated C, compiled with warnings as errors, against the CasADi VM (STYLE.md)."""

import shutil

import numpy as np
import pytest

from fuzzy.controller import FuzzySettings, mamdani_bank, mamdani_function
from model.compute.compiled import STRICT_FLAGS, CompileOptions, compile_function, library_path
from model.dynamics import build_plant
from model.integrator import make_stepper

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")


@pytest.mark.parametrize("settings", [FuzzySettings(), FuzzySettings("min", "min", "mom")],
                         ids=lambda s: s.label)
def test_compiled_controller_equals_virtual_machine(settings, tmp_path):
    n = 2000
    f = mamdani_function(settings=settings, name="fz_ctl").map(n)
    strict = CompileOptions(cache=tmp_path, flags=STRICT_FLAGS, fallback=False)
    compiled = compile_function(f, strict)
    rng = np.random.default_rng(7)
    e = rng.uniform(-0.08, 0.08, (1, n))
    de = rng.uniform(-0.5, 0.5, (1, n))
    e[0, :50] = np.arange(-25, 25) / 75.0  # apexes and midpoints (ties)
    c = rng.normal(scale=200.0, size=7)
    g = np.array([25.0, 4.0])
    np.testing.assert_allclose(np.asarray(compiled(e, de, c, g)), np.asarray(f(e, de, c, g)),
                               rtol=1e-15, atol=1e-12)


def test_plant_step_compiles_warning_free_and_matches_vm(tmp_path):
    plant = build_plant(active=True)
    st = make_stepper(plant, n_steps=50, name="strict_plant")
    strict = CompileOptions(cache=tmp_path, flags=STRICT_FLAGS, fallback=False)
    ext = compile_function(st.chunk, strict)
    rng = np.random.default_rng(1)
    x0 = rng.normal(size=plant.nx) * 1e-2
    U = rng.normal(size=(5, 50)) * 100
    D = rng.normal(size=(10, 50)) * 1e-2
    from model.parameters import Parameters
    c = np.r_[Parameters().to_vector(), 1e-3]
    for a, b in zip(ext(x0, U, D, c), st.chunk(x0, U, D, c)):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-14, atol=1e-14)


def test_library_named_by_hash_and_reused(tmp_path):
    opts = CompileOptions(cache=tmp_path)
    f = mamdani_bank(5, name="fz_bank")
    path = library_path(f, opts)
    assert path.name.startswith("fz_bank_") and path.suffix == ".so"
    compile_function(f, opts)
    stamp = path.stat().st_mtime_ns
    compile_function(f, opts)  # cached: not rebuilt in place
    assert path.stat().st_mtime_ns == stamp
    other = mamdani_bank(5, FuzzySettings("min", "prod", "cog"), name="fz_bank")
    assert library_path(other, opts) != path
    assert library_path(f, CompileOptions(cache=tmp_path, flags=("-O2", "-shared", "-fPIC"))) != path


def test_disabled_compilation_returns_the_vm_function():
    f = mamdani_bank(5, name="fz_vm")
    assert compile_function(f, CompileOptions(enabled=False)) is f


def test_missing_compiler_warns_and_falls_back():
    from model.compute.compiled import CompilerWarning
    f = mamdani_bank(5, name="fz_nocc")
    with pytest.warns(CompilerWarning, match="not found"):
        assert compile_function(f, CompileOptions(compiler="no-such-cc-here")) is f
