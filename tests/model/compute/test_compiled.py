"""model.compute.compiled: generated C compiled with warnings as errors and checked
against the CasADi VM (STYLE.md); the checked compile cache (damaged libraries
rebuilt, killed builds cleaned, concurrent builds safe) and the fallback to the
virtual machine with one warning (docs/model.md, Reliability)."""

import os
import shutil
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from fuzzy.controller import FuzzySettings, mamdani_bank, mamdani_function
from model.compute.compiled import (STALE_BUILD_AGE_S, STRICT_FLAGS, CompileOptions,
                                    CompilerWarning, clean_stale_builds, compile_function,
                                    compile_source, generate_source, library_path,
                                    library_problem, record_path)
from model.dynamics import build_plant
from model.integrator import make_stepper

ROOT = Path(__file__).resolve().parents[3]
needs_gcc = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")


@needs_gcc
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


@needs_gcc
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


@needs_gcc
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


def _probe(name: str) -> ca.Function:
    """A small function whose library the cache tests build."""
    x = ca.SX.sym("x", 3)
    return ca.Function(name, [x], [ca.sin(x) * 2 + x ** 2])


def build(cache, name: str = "relprobe", **options) -> tuple[Path | None, list[str]]:
    """The library of :func:`_probe` built (or found) in ``cache`` by ``compile_source``, not
    loaded, and the messages of the compiler warnings raised meanwhile."""
    opts = CompileOptions(**{"compiler": "gcc", "cache": Path(cache), **options})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        lib = compile_source(name, generate_source(_probe(name)), opts)
    return lib, [str(w.message) for w in caught if issubclass(w.category, CompilerWarning)]


def compiled_with_warnings(options: CompileOptions, name: str = "relvm"):
    """``compile_function`` of :func:`_probe` and the compiler warnings it raised."""
    f = _probe(name)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        g = compile_function(f, options)
    v = np.array([0.1, 0.2, 0.3])
    np.testing.assert_allclose(np.asarray(g(v)).ravel(), np.asarray(f(v)).ravel())
    return g is not f, [str(w.message) for w in caught if issubclass(w.category, CompilerWarning)]


@needs_gcc
@pytest.mark.parametrize("damage", ["truncate", "empty", "swap", "no-record"])
def test_damaged_cached_library_is_rebuilt_with_one_warning(tmp_path, damage):
    """Damaged libraries are never loaded (checked with ``compile_source``, which does not
    load): rebuilt to the same bytes with one warning, then reused without a word."""
    lib, caught = build(tmp_path)
    assert caught == [] and lib.is_file() and record_path(lib).is_file()
    good = lib.read_bytes()
    if damage == "truncate":
        os.truncate(lib, 1000)
    elif damage == "empty":
        lib.write_bytes(b"")
    elif damage == "swap":  # another valid library under this name
        other, _ = build(tmp_path, "relother")
        shutil.copy(other, lib)
    else:
        record_path(lib).unlink()
    again, caught = build(tmp_path)
    assert again == lib and len(caught) == 1 and "rebuilding" in caught[0], caught
    assert lib.read_bytes() == good
    assert build(tmp_path) == (lib, [])  # sound again
    f = _probe("relprobe")
    loaded = ca.external("relprobe", str(lib))
    v = np.array([0.1, 0.2, 0.3])
    np.testing.assert_allclose(np.asarray(loaded(v)).ravel(), np.asarray(f(v)).ravel())


@needs_gcc
@pytest.mark.parametrize("record", ["fifo", "deep", "loop", "types"])
def test_a_record_that_is_no_file_or_damaged_is_a_rebuild_never_a_hang(tmp_path, record):
    """A FIFO, a link loop, deeply nested JSON or mistyped fields in place of a library's
    record: the library is rebuilt with one warning, at once."""
    from tests.guards import within
    lib, _ = build(tmp_path)
    rec = record_path(lib)
    rec.unlink()
    if record == "fifo":
        os.mkfifo(rec)
    elif record == "deep":
        rec.write_text("[" * 100_000 + "]" * 100_000)
    elif record == "loop":
        rec.symlink_to(rec)
    else:
        rec.write_text('{"bytes": "12", "sha256": 5}')
    assert within(30, lambda: library_problem(lib)) == "its record of size and digest is damaged"
    again, caught = within(120, lambda: build(tmp_path))
    assert again == lib and len(caught) == 1 and "rebuilding" in caught[0], caught
    assert rec.is_file() and not rec.is_symlink() and library_problem(lib) is None


@needs_gcc
def test_library_problem_reports_size_and_digest(tmp_path):
    lib, _ = build(tmp_path)
    assert library_problem(lib) is None
    data = bytearray(lib.read_bytes())
    data[-1] ^= 0xFF
    lib.write_bytes(bytes(data))
    assert "SHA-256" in library_problem(lib)
    os.truncate(lib, 1000)
    assert "1000 bytes" in library_problem(lib)


def test_stale_build_folders_are_cleaned_fresh_ones_kept(tmp_path):
    old, fresh = tmp_path / "tmpold123", tmp_path / "tmpnew456"
    for d in (old, fresh):
        d.mkdir()
        (d / "x.c").write_text("int x;")
    past = time.time() - STALE_BUILD_AGE_S - 60
    os.utime(old, (past, past))
    keep = tmp_path / "veh_x.so"
    keep.write_bytes(b"lib")
    os.utime(keep, (past, past))
    assert clean_stale_builds(tmp_path) == [old]
    assert not old.exists() and fresh.is_dir() and keep.is_file()


@needs_gcc
def test_killed_build_leftovers_removed_by_next_build(tmp_path):
    left = tmp_path / "tmpkilled"
    left.mkdir()
    (left / "relprobe.c").write_text("/* half */")
    past = time.time() - STALE_BUILD_AGE_S - 1
    os.utime(left, (past, past))
    lib, caught = build(tmp_path)
    assert lib.is_file() and caught == []
    assert not left.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("tmp")]


def test_failing_compiler_falls_back_with_one_warning(tmp_path):
    gcc = tmp_path / "bin" / "gcc"
    gcc.parent.mkdir()
    gcc.write_text("#!/bin/sh\necho 'gcc: fatal error: broken' >&2\nexit 1\n")
    gcc.chmod(0o755)
    compiled, caught = compiled_with_warnings(CompileOptions(compiler=str(gcc),
                                                             cache=tmp_path / "cache"))
    assert not compiled and len(caught) == 1, caught
    assert "virtual machine" in caught[0] and "broken" in caught[0]


def test_cc_false_falls_back_with_one_warning(tmp_path):
    compiled, caught = compiled_with_warnings(CompileOptions(compiler="false", cache=tmp_path))
    assert not compiled and len(caught) == 1 and "'false' failed" in caught[0], caught


@pytest.mark.parametrize("where", ["file", "/sys/x", "/proc/nope"])
def test_unusable_cache_folder_falls_back_with_one_warning(tmp_path, where):
    cache = Path(where)
    if where == "file":
        cache = tmp_path / "afile"
        cache.write_text("not a folder")
    compiled, caught = compiled_with_warnings(CompileOptions(compiler="gcc", cache=cache))
    assert not compiled and len(caught) == 1, caught
    assert "compile cache" in caught[0] and "unusable" in caught[0]


def test_fallback_false_keeps_the_compiler_error(tmp_path):
    x = ca.SX.sym("x")
    f = ca.Function("relstrict", [x], [2 * x])
    with pytest.raises(RuntimeError, match="compiling generated code failed"):
        compile_function(f, CompileOptions(compiler="false", cache=tmp_path, fallback=False))


# Builds and evaluates the probe in its own process; prints "ok <compiled?>".
_PROBE = textwrap.dedent("""
    import casadi as ca, numpy as np, sys
    from model.compute.compiled import compile_function
    x = ca.SX.sym("x", 3)
    f = ca.Function(sys.argv[1], [x], [ca.sin(x) * 2 + x ** 2])
    g = compile_function(f)
    v = np.array([0.1, 0.2, 0.3])
    assert np.allclose(np.asarray(g(v)).ravel(), np.asarray(f(v)).ravel())
    print("ok", g is not f)
""")


@pytest.mark.slow
@needs_gcc
def test_concurrent_builds_of_one_library_both_succeed(tmp_path):
    """Two processes build the same library into one cache at once."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), ABCF_CACHE_DIR=str(tmp_path))
    env.pop("CC", None)
    procs = [subprocess.Popen([sys.executable, "-c", _PROBE, "relconc"], cwd=ROOT, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
             for _ in range(2)]
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0 and out.split() == ["ok", "True"], err
        assert "Warning" not in err
    lib = next(tmp_path.glob("relconc_*.so"))
    assert library_problem(lib) is None
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("tmp")]


@needs_gcc
def test_two_builds_give_the_same_bytes(tmp_path):
    """Why concurrent builds are safe: record and library of either build agree."""
    a, _ = build(tmp_path / "a", "reldet")
    b, _ = build(tmp_path / "b", "reldet")
    assert a.name == b.name and a.read_bytes() == b.read_bytes()
    assert record_path(a).read_bytes() == record_path(b).read_bytes()
