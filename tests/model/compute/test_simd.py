"""The vectorised batch kernel gives the scalar kernel's numbers to the last bit."""

import shutil
import warnings

import casadi as ca
import numpy as np
import pytest

from model.compute.batch import BatchCostRunner
from model.compute.compiled import CompileOptions, CompilerWarning
from model.compute.cpu import ISAS, best_isa, cpu_flags, isa_by_name, vector_isas
from model.dynamics import build_plant
from model.feedback import controlled_signals, corner_feedback
from model.compute.kernel_source import KernelUnavailable, kernel_source
from model.roads.profiles import sine_road, step_road
from model.compute.simd import LaneKernel, aligned_zeros

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")

FIELDS = ("ise", "peak", "pressure_ratio", "saturated_steps", "clamped_steps", "diverged",
          "overpressure", "relief_steps", "stop_steps", "airborne_steps")


def _isa_params():
    have = {i.name for i in vector_isas()}
    return [pytest.param(i.name, marks=pytest.mark.skipif(
        i.name not in have, reason=f"this CPU has no {i.name.upper()} (flags: "
                                   f"{' '.join(sorted(f for f in cpu_flags() if 'avx' in f))})"))
            for i in ISAS]


@pytest.fixture(scope="module")
def training():
    """The ABCF training loop's runner pieces and a batch of 11 candidates' theta."""
    from tuning.closed_loop import TrainingLoop
    loop = TrainingLoop(workers=1, compile=CompileOptions(kernel="scalar"))
    rng = np.random.default_rng(3)
    centres = rng.uniform(-500, 500, (11, 5, 7))
    centres[2] *= 60.0  # far outside the bounds: over-pressure
    centres[5] *= 1e4   # runaway
    theta = np.array([loop.theta(c) for c in centres])
    ref = loop.runner.run(loop.road, loop.parameters, theta)
    return loop, theta, ref


def _runner(loop, **kw):
    r = loop.runner
    opts = CompileOptions(**{k: kw.pop(k) for k in ("sine", "reciprocals") if k in kw})
    return BatchCostRunner(r.plant, _errors(r.plant), r.controller, workers=kw.pop("workers", 1),
                           compile=opts, name="abcf_cost", **kw)


def _errors(plant):
    m = ca.SX.sym("m", len(plant.measurement_names))
    z, _ = controlled_signals(plant, m)
    return ca.Function("abcf_errors", [m], [-z])


def _assert_same(a, b):
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)


@pytest.mark.parametrize("isa", _isa_params())
def test_vector_kernel_equals_scalar_to_the_bit_on_training_runs(training, isa):
    loop, theta, ref = training
    assert ref.overpressure.any() or ref.diverged.any()  # the flags are exercised
    assert np.isfinite(ref.ise[~ref.rejected]).all() and (~ref.rejected).sum() >= 5
    runner = _runner(loop, kernel="simd", isa=isa_by_name(isa), workers=2)
    assert runner.kernel == "simd" and runner.lanes == isa_by_name(isa).lanes
    out = runner.run(loop.road, loop.parameters, theta)  # 11 runs: padded lanes
    _assert_same(out, ref)


@pytest.mark.parametrize("isa", _isa_params())
def test_changed_arithmetic_is_the_same_in_both_kernels(training, isa):
    loop, theta, ref = training
    kw = dict(sine="polynomial", reciprocals=True)
    scalar = _runner(loop, kernel="scalar", **kw)
    vector = _runner(loop, kernel="simd", isa=isa_by_name(isa), **kw)
    assert scalar.kernel == "scalar" and vector.kernel == "simd"
    a = scalar.run(loop.road, loop.parameters, theta)
    b = vector.run(loop.road, loop.parameters, theta)
    _assert_same(a, b)
    # runs beyond supply pressure are kept now (relief valve) but are chaotic: a change in
    # the last bits grows to percent, so the closeness check takes the well-behaved runs
    ok = ~ref.rejected & ~ref.overpressure
    assert ok.sum() >= 5
    np.testing.assert_array_equal(a.rejected, ref.rejected)
    np.testing.assert_allclose(a.ise[ok], ref.ise[ok], rtol=1e-9)
    assert not np.array_equal(a.ise[ok], ref.ise[ok])  # it is another arithmetic


def test_scalar_twin_equals_casadi_chunk(training):
    loop, theta, ref = training
    twin = LaneKernel(loop.runner.stepper, None, CompileOptions())
    runner = _runner(loop, kernel="scalar")
    runner._vector, runner.lanes = twin, 1  # the twin through the lane path
    _assert_same(runner.run(loop.road, loop.parameters, theta[:3]),
                 loop.runner.run(loop.road, loop.parameters, theta[:3]))


@pytest.mark.skipif(best_isa() is None, reason="this CPU has neither AVX2 nor AVX-512")
def test_other_roads_parameters_and_torques_per_lane():
    from model.parameters import Parameters
    plant = build_plant(active=True)
    m = ca.SX.sym("m", len(plant.measurement_names))
    z, _ = controlled_signals(plant, m)
    signals = ca.Function("corner_errors", [m], [z])
    ctl = corner_feedback(plant)
    kw = dict(chunk_steps=400, name="lanes_misc")
    t = np.arange(3001) * 1e-3
    roads = [sine_road(t, 0.01, 1.0), step_road(t, 0.02), sine_road(t, 0.005, 2.0)]
    flat = Parameters().to_flat()
    params = [Parameters(), Parameters().with_overrides({"M_s": 1.1 * flat["M_s"]}),
              Parameters().with_overrides({"k_s1": 0.8 * flat["k_s1"]})]
    scalar = BatchCostRunner(plant, signals, ctl, kernel="scalar", **kw)
    vector = BatchCostRunner(plant, signals, ctl, kernel="simd", **kw)
    a = scalar.run(roads, params, torque_x=[0.0, 300.0, -200.0], torque_y=[10.0, 0.0, 0.0])
    b = vector.run(roads, params, torque_x=[0.0, 300.0, -200.0], torque_y=[10.0, 0.0, 0.0])
    _assert_same(a, b)
    assert len(set(a.ise[:, 0])) == 3  # the lanes really differ


def test_kernel_choice(monkeypatch, training):
    loop = training[0]
    assert _runner(loop, kernel="scalar").kernel == "scalar"
    with pytest.raises(ValueError, match="kernel must be one of"):
        _runner(loop, kernel="vector")
    with pytest.raises(ValueError, match="kernel must be one of"):
        CompileOptions(kernel="fast")
    monkeypatch.setattr("model.compute.batch.best_isa", lambda: None)
    with pytest.raises(ValueError, match="AVX2 or AVX-512"):
        _runner(loop, kernel="simd")
    assert _runner(loop, kernel="auto").kernel == "scalar"


def test_cpu_flags_choose_the_widest_set():
    assert best_isa(frozenset({"avx2", "avx512f", "sse2"})).name == "avx512"
    assert best_isa(frozenset({"avx2"})).lanes == 4
    assert best_isa(frozenset({"sse2"})) is None
    with pytest.raises(ValueError, match="unknown instruction set"):
        isa_by_name("neon")


def test_source_with_an_unknown_operation_is_refused_and_batches_fall_back(training):
    loop = training[0]
    x = ca.SX.sym("x", 4)
    odd = ca.Function("odd_step", [x[:1], x[1:2], x[2:3], x[3:]], [ca.tanh(x[0]), x[1]])
    with pytest.raises(KernelUnavailable, match="tanh"):
        kernel_source(odd, 8)
    r = loop.runner
    m = ca.SX.sym("m", len(r.plant.measurement_names))
    z, _ = controlled_signals(r.plant, m)
    signals = ca.Function("tanh_errors", [m], [ca.tanh(z)])
    isa = best_isa() or ISAS[-1]
    with pytest.warns(CompilerWarning, match="tanh") as caught:
        runner = BatchCostRunner(r.plant, signals, r.controller, chunk_steps=200, name="tanh_cost",
                                 isa=isa)
    assert len(caught) == 1 and runner.kernel == "scalar"


@pytest.mark.skipif(best_isa() is None, reason="this CPU has neither AVX2 nor AVX-512")
def test_damaged_vector_library_is_rebuilt_with_one_warning(tmp_path, training):
    loop = training[0]
    opts = CompileOptions(cache=tmp_path)
    k = LaneKernel(loop.runner.stepper, best_isa(), opts)
    lib = k.library
    assert lib.with_name(lib.name + ".sha256.json").is_file()
    damaged = tmp_path / "damaged"
    damaged.write_bytes(lib.read_bytes()[:1000])
    damaged.replace(lib)  # a new file: the one loaded above stays mapped intact
    with pytest.warns(CompilerWarning, match="damaged") as caught:
        k2 = LaneKernel(loop.runner.stepper, best_isa(), opts)
    assert len(caught) == 1 and k2.library == lib and lib.stat().st_size > 1000


@pytest.mark.skipif(best_isa() is None, reason="this CPU has neither AVX2 nor AVX-512")
def test_failing_compiler_gives_one_warning_and_the_virtual_machine(tmp_path, training):
    loop, theta, ref = training
    r = loop.runner
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        runner = BatchCostRunner(r.plant, _errors(r.plant), r.controller, chunk_steps=3000,
                                 compile=CompileOptions(compiler="false", cache=tmp_path),
                                 name="abcf_cost")
    ours = [w for w in caught if issubclass(w.category, CompilerWarning)]
    assert len(ours) == 1 and "virtual machine" in str(ours[0].message)
    assert runner.kernel == "scalar" and isinstance(runner.chunk, ca.Function)


@pytest.mark.skipif(best_isa() is None, reason="this CPU has neither AVX2 nor AVX-512")
def test_lane_arrays_are_checked(training):
    isa = best_isa()
    k = LaneKernel(training[0].runner.stepper, isa, CompileOptions())
    L = k.lanes
    good = [aligned_zeros((k.nx, L)), aligned_zeros((k.na, L)), aligned_zeros((5, k.nd, L)),
            aligned_zeros((k.nc, L)), aligned_zeros((k.nx, L)), aligned_zeros((k.na, L))]
    with pytest.raises(ValueError, match="shape"):
        k.advance(np.zeros((k.nx, L + 1)), *good[1:])
    with pytest.raises(ValueError, match="boundary"):
        raw = aligned_zeros((k.nx * L + 1,))
        k.advance(raw[1:].reshape(k.nx, L), *good[1:])


def test_kernel_argument_helper():
    import argparse
    from model.compute.kernel_option import add_kernel_argument, kernel_compile_options
    p = argparse.ArgumentParser()
    add_kernel_argument(p)
    default = kernel_compile_options(p.parse_args([]))
    assert (default.kernel, default.sine, default.reciprocals) == ("auto", "libm", False)
    fast = kernel_compile_options(p.parse_args(["--kernel", "scalar", "--arithmetic", "fast"]))
    assert (fast.kernel, fast.sine, fast.reciprocals) == ("scalar", "polynomial", True)
    with pytest.raises(SystemExit):
        p.parse_args(["--kernel", "gpu"])
    q = argparse.ArgumentParser()
    add_kernel_argument(q, arithmetic=False)
    assert not hasattr(q.parse_args([]), "arithmetic")


def test_plan_groups_covers_every_run_once_and_balances_threads():
    from model.compute.simd import plan_groups
    for n in (1, 5, 11, 20, 37):
        for workers in (1, 2, 3):
            for lanes, cost in (((8, 4), (1.0, 0.55)), ((8,), (1.0,)), ((4,), (1.0,))):
                calls = plan_groups(n, lanes, cost, workers)
                runs = [r for _, first, count in calls for r in range(first, first + count)]
                assert runs == list(range(n))
                assert all(0 < count <= lanes[k] for k, _, count in calls)
    # 20 candidates, AVX-512 and AVX2, 2 threads: 8 + 8 + 4, not 8 + 8 + 8 (4 lanes wasted)
    assert [c for _, _, c in plan_groups(20, (8, 4), (1.0, 0.55), 2)] == [8, 8, 4]
    assert [k for k, _, _ in plan_groups(20, (8, 4), (1.0, 0.55), 2)] == [0, 0, 1]


def test_polynomial_sine_is_accurate_and_used_by_compiled_simulations(tmp_path):
    from model.compute.compiled import SINE_POLYNOMIAL, compile_function, polynomial_sine_source
    from model.integrator import make_stepper
    assert "casadi_sinpoly" in polynomial_sine_source("#include <math.h>\nx=sin(y);\n")
    x = ca.SX.sym("x")
    f = ca.Function("sine_probe", [x], [ca.sin(x)])
    poly = compile_function(f, CompileOptions(cache=tmp_path, sine="polynomial", fallback=False))
    libm = compile_function(f, CompileOptions(cache=tmp_path, fallback=False))
    grid = np.linspace(-np.pi / 2, np.pi / 2, 2001)
    p = np.array([float(poly(v)) for v in grid])
    exact = np.array([float(libm(v)) for v in grid])
    assert np.max(np.abs(p - exact) / np.maximum(np.abs(exact), 1e-300)) < 4e-16
    assert not np.array_equal(p, exact)  # another arithmetic, by an ulp here and there
    for far in (1.7, -3.0, 40.0):  # outside its range: libm's sine, bit for bit
        assert float(poly(far)) == float(libm(far))
    assert np.isnan(float(poly(np.nan)))
    assert "p = p*x2" in SINE_POLYNOMIAL
    st = make_stepper(build_plant(active=True), n_steps=20, name="poly_plant")
    assert compile_function(st.chunk, CompileOptions(cache=tmp_path, sine="polynomial",
                                                     fallback=False)) is not st.chunk


def test_an_instruction_set_the_cpu_lacks_is_refused(monkeypatch, training):
    monkeypatch.setattr("model.compute.batch.vector_isas", lambda: ())
    with pytest.raises(ValueError, match="this CPU has no AVX512"):
        _runner(training[0], kernel="simd", isa=isa_by_name("avx512"))


def test_fast_arithmetic_keeps_the_seed0_centres():
    """The fast arithmetic moves costs by ~1e-11 but, measured, not one bit of the
    default tuning's centres: the fact a decision to make it the default needs."""
    import json
    from pathlib import Path

    from tuning.closed_loop import TrainingLoop
    from tuning.settings import TuningSettings
    from tuning.tune import tune
    pin = Path(__file__).parents[2] / "tuning" / "data" / "abc_seed0_centres.json"
    pinned = np.array(json.loads(pin.read_text())["centres_table3_layout"])
    loop = TrainingLoop(compile=CompileOptions(sine="polynomial", reciprocals=True))
    result = tune(TuningSettings(), loop=loop)
    np.testing.assert_array_equal(result.centres.T, pinned)
