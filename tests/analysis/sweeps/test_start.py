"""analysis.sweeps.start and python -m analysis.start_effect: J of a sweep from the rest
state against J from the zero state."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from analysis.start_effect import main
from analysis.sweeps import ContenderSpec, SweepSettings, define_sweeps, evaluate_sweep
from analysis.sweeps.start import (START_FILE, read_start_effect, start_effect,
                                   write_start_effect)
from model.controllers.abcf import TABLE3
from tests.cli import run_in_process


def _biased() -> ContenderSpec:
    """ABCF with a ZE centre c4 of 150 N in every controller: it rests off zero."""
    c = np.array(TABLE3, float)
    c[:, 3] = 150.0
    return ContenderSpec("abcf", tuple(map(tuple, c.tolist())), source="test: biased c4")


@pytest.fixture(scope="module")
def fig13b():
    return define_sweeps(["fig13b"], SweepSettings.quick(points=2, duration=2.0))


@pytest.fixture(scope="module")
def effect(fig13b):
    return start_effect(fig13b, _biased(), workers=2)


def test_zero_start_is_the_runner_from_zero(fig13b):
    spec = _biased()
    runner = spec.cost_runner(workers=2)
    zero = evaluate_sweep(fig13b[0], runner, spec.name, start_at_rest=False)
    assert zero.at_rest.all()
    road = fig13b[0].road.build(fig13b[0].points[0].road)
    direct = runner.run([road], [fig13b[0].parameters(0)])
    np.testing.assert_array_equal(zero.ise[0], direct.ise[0])


def test_start_effect_compares_both_starts(effect, fig13b):
    s = effect["sweeps"]["fig13b"]
    assert effect["contender"] == "ABCF" and effect["point5"] == "seat"
    assert len(s["J_rest"]) == len(s["J_zero"]) == fig13b[0].n == len(s["relative"])
    assert all(s["at_rest"])
    rel = np.array(s["J_rest"]) / np.array(s["J_zero"]) - 1.0
    np.testing.assert_allclose(s["relative"], rel, rtol=1e-12)
    assert np.max(np.abs(rel)) > 1e-6       # the biased ABCF's start-up transient counts


def test_file_round_trip_and_errors(effect, tmp_path):
    assert write_start_effect(effect, tmp_path) == tmp_path / START_FILE
    assert read_start_effect(tmp_path)["sweeps"]["fig13b"]["J_rest"] == \
        effect["sweeps"]["fig13b"]["J_rest"]
    (tmp_path / "old.json").write_text(json.dumps({"schema_version": 0}))
    with pytest.raises(ValueError, match="schema version"):
        read_start_effect(tmp_path / "old.json")
    with pytest.raises(ValueError, match="no sweep"):
        start_effect((), _biased())


def test_cli_writes_the_file_and_refuses_a_bad_sweep(tmp_path, capsys, monkeypatch):
    import analysis.start_effect

    asked = []

    def short(names, settings):  # the command's settings, run for 2 s instead of 20 s
        asked.append((list(names), settings))
        return define_sweeps(names, dataclasses.replace(settings, duration=2.0))

    monkeypatch.setattr(analysis.start_effect, "define_sweeps", short)
    run = run_in_process(main, ["--sweeps", "fig13c", "--points", "2", "--quiet", "--out",
                                str(tmp_path / "s")], capsys)
    assert run.returncode == 0, run.stderr
    assert asked == [(["fig13c"], SweepSettings(points=2))]
    data = read_start_effect(tmp_path / "s")
    assert list(data["sweeps"]) == ["fig13c"] and len(data["sweeps"]["fig13c"]["J_rest"]) == 2
    bad = run_in_process(main, ["--sweeps", "nope", "--out", str(tmp_path / "t")], capsys)
    assert bad.returncode == 2 and "unknown sweep 'nope'" in bad.stderr
