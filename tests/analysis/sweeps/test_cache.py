"""analysis.sweeps.cache and run_sweeps' use of it: hits, keys, and edited, damaged or
unwritable cache files (a warning and a recomputation, never a failure)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from analysis import sweeps as sw
from analysis.sweeps import ContenderSpec, SweepSettings, contender_specs, define_sweeps, run_sweeps
from analysis.sweeps import cli


def test_cache_hit_returns_identical_results_without_recomputing(tmp_path, monkeypatch):
    specs = define_sweeps(["fig13d", "spring"], SweepSettings.quick(duration=2.0,
                                                                    training_periods=0.5))
    contenders = contender_specs(["passive"])
    built = []
    real = ContenderSpec.cost_runner

    def counting(self, workers=2, compile=None):
        built.append(self.kind)
        return real(self, workers, compile)

    monkeypatch.setattr(ContenderSpec, "cost_runner", counting)
    first = run_sweeps(specs, contenders, cache_dir=tmp_path)
    assert built == ["passive"]
    assert len(list(tmp_path.glob("*.json"))) == 2

    def refuse(*args, **kwargs):
        raise AssertionError("recomputed a cached sweep")

    monkeypatch.setattr(sw.run, "evaluate_sweep", refuse)
    monkeypatch.setattr(ContenderSpec, "cost_runner", refuse)
    second = run_sweeps(specs, contenders, cache_dir=tmp_path)
    for s in specs:
        a, b = first.costs[s.name]["passive"], second.costs[s.name]["passive"]
        assert b.cached and not a.cached
        for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged"):
            assert np.array_equal(getattr(a, k), getattr(b, k))
    # another setting is another key; --no-cache recomputes
    with pytest.raises(AssertionError, match="recomputed"):
        run_sweeps(specs, contenders, cache_dir=tmp_path, use_cache=False)
    other = define_sweeps(["fig13d"], SweepSettings.quick(duration=2.0, road_seed=1))
    with pytest.raises(AssertionError, match="recomputed"):
        run_sweeps(other, contenders, cache_dir=tmp_path)


def test_cache_key_depends_on_settings_and_provenance():
    (a,) = define_sweeps(["fig13a"], SweepSettings(points=3))
    (b,) = define_sweeps(["fig13a"], SweepSettings(points=4))
    p, q = ContenderSpec("passive"), contender_specs(["abcf"])[0]
    v, code = {"casadi": "1"}, "x"
    assert sw.cache_key(a, p, v, code) == sw.cache_key(a, p, v, code)
    keys = {sw.cache_key(a, p, v, code), sw.cache_key(b, p, v, code),
            sw.cache_key(a, q, v, code), sw.cache_key(a, p, {"casadi": "2"}, code),
            sw.cache_key(a, p, v, "y")}
    assert len(keys) == 5


def test_code_fingerprint_hashes_the_model_and_the_abcf_controller(tmp_path, monkeypatch):
    """The fingerprint reads model/ with its subpackages (model/controllers/abcf.py),
    fuzzy/ and the contenders."""
    from analysis.sweeps import cache
    root = cache._ROOT
    assert (root / "model" / "dynamics.py").exists()
    assert (root / "model" / "controllers" / "abcf.py").exists()
    before = sw.code_fingerprint()
    fake = tmp_path / "root"
    for f in ("model/dynamics.py", "model/controllers/abcf.py", "fuzzy/rules.py",
              "analysis/contenders.py"):
        (fake / f).parent.mkdir(parents=True, exist_ok=True)
        (fake / f).write_bytes((root / f).read_bytes())
    monkeypatch.setattr(cache, "_ROOT", fake)
    a = sw.code_fingerprint()
    (fake / "model" / "controllers" / "abcf.py").write_text("# changed\n")
    b = sw.code_fingerprint()
    assert b != a
    (fake / "fuzzy" / "rules.py").write_text("# changed\n")
    assert sw.code_fingerprint() != b
    monkeypatch.undo()
    assert sw.code_fingerprint() == before


def test_a_stale_or_broken_cache_file_is_a_miss(tmp_path):
    from analysis.sweeps import cache
    (spec,) = define_sweeps(["fig13a"], SweepSettings(points=2))
    c = ContenderSpec("passive")
    key = sw.cache_key(spec, c, {}, "x")
    path = cache.cache_path(tmp_path, spec, c, key)
    assert cache.load_cached(path, spec, key) is None  # missing: a silent miss
    path.write_text("{not json")
    with pytest.warns(cache.CacheWarning, match="is not JSON"):
        assert cache.load_cached(path, spec, key) is None
    ise = np.full((2, 6), 1e-4)
    z = np.zeros(2)
    costs = sw.SweepCosts("fig13a", "passive", 1e-3, ise, ise, z, z, z, z > 0)
    cache.store(path, key, spec, c, costs, {}, "x")
    back = cache.load_cached(path, spec, key)
    assert back is not None and back.cached and np.array_equal(back.ise, ise)
    with pytest.warns(cache.CacheWarning, match="another sweep"):
        assert cache.load_cached(path, spec, "another key") is None
    (longer,) = define_sweeps(["fig13a"], SweepSettings(points=3))
    with pytest.warns(cache.CacheWarning, match="holds 2 points, not 3"):
        assert cache.load_cached(path, longer, key) is None  # another number of points


@pytest.mark.parametrize("entry,message", [
    ("fifo", "cannot be read: it is not a regular file (a pipe)"),
    ("loop", "cannot be read: it is a loop of symbolic links"),
    ("deep", "is nested 100000 levels deep"),
])
def test_a_cache_entry_that_is_no_file_or_too_deep_is_a_miss_at_once(tmp_path, entry, message):
    import os
    from analysis.sweeps import cache
    from tests.guards import within
    (spec,) = define_sweeps(["fig13a"], SweepSettings(points=2))
    c = ContenderSpec("passive")
    key = sw.cache_key(spec, c, {}, "x")
    path = cache.cache_path(tmp_path, spec, c, key)
    path.parent.mkdir(parents=True, exist_ok=True)
    if entry == "fifo":
        os.mkfifo(path)
    elif entry == "loop":
        path.symlink_to(path)
    else:
        path.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.warns(cache.CacheWarning, match=re.escape(f"cache file {path} {message}")):
        assert within(10, lambda: cache.load_cached(path, spec, key)) is None
    ise = np.full((2, 6), 1e-4)
    z = np.zeros(2)
    costs = sw.SweepCosts("fig13a", "passive", 1e-3, ise, ise, z, z, z, z > 0)
    cache.store(path, key, spec, c, costs, {}, "x")  # rebuilt: replaces what was there
    back = cache.load_cached(path, spec, key)
    assert back is not None and back.cached and np.array_equal(back.ise, ise)


QUICK = ["--quick", "--sweeps", "fig13a", "--contenders", "passive", "--duration", "1",
         "--quiet"]


def _only_cache_file(out: Path) -> Path:
    (path,) = (out / "cache").glob("*.json")
    return path


def test_an_edited_or_damaged_cache_file_is_recomputed_with_a_warning(tmp_path, capsys):
    out = tmp_path / "out"
    argv = QUICK + ["--out", str(out)]
    assert cli.main(argv) == 0
    first = sw.read_outputs(out)
    capsys.readouterr()
    path = _only_cache_file(out)
    data = json.loads(path.read_text())
    data["costs"]["ise"][0][0] *= 2.0  # valid JSON, one number changed
    path.write_text(json.dumps(data))
    assert cli.main(argv) == 0
    err = capsys.readouterr()
    assert f"warning: cache file {path} was edited or damaged" in err.err
    assert "0 of 1 sweep runs from the cache" in err.out
    again = sw.read_outputs(out)
    assert again["sweeps"]["fig13a"]["J"] == first["sweeps"]["fig13a"]["J"]
    assert again["sweeps"]["fig13a"]["cached"] == {"passive": False}
    # the rewritten file is sealed again: a hit
    assert cli.main(argv) == 0
    assert "1 of 1 sweep runs from the cache" in capsys.readouterr().out
    # damaged (truncated): a warned miss too
    path.write_bytes(path.read_bytes()[:100])
    assert cli.main(argv) == 0
    err = capsys.readouterr()
    assert f"warning: cache file {path} is not JSON" in err.err
    assert sw.read_outputs(out)["sweeps"]["fig13a"]["J"] == first["sweeps"]["fig13a"]["J"]


def test_a_cache_file_that_cannot_be_written_is_a_warning_not_a_failure(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    path = _only_cache_file(out)
    path.unlink()
    path.mkdir()  # a folder where the cache file goes: it cannot be read or written
    capsys.readouterr()
    assert cli.main(QUICK + ["--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"warning: cache file {path} cannot be read" in err
    assert f"warning: cache file {path} cannot be written" in err
    assert sw.read_outputs(out)["sweeps"]["fig13a"]["cached"] == {"passive": False}
