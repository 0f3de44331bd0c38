"""Centre structure: free or antisymmetric (c_{8-k} = -c_k, c4 = 0), with or without --symmetric."""

import json

import numpy as np
import pytest

from tuning.checkpoint import CHECKPOINT_NAME
from tuning.fingerprint import run_fingerprint
from tuning.settings import TuningSettings, check_training, expand_centres
from tuning.tune import tune

SMALL = dict(n_food=4, cycles=2, periods=0.5)


def _check_antisymmetric(centres):
    centres = np.asarray(centres)
    assert centres.shape == (5, 7)
    assert np.all(centres[:, 3] == 0.0)  # c4 = 0 exactly
    for k in range(7):  # c_{8-k} = -c_k, 1-based; index j -> 6 - j
        np.testing.assert_array_equal(centres[:, 6 - k], -centres[:, k])
    assert np.any(centres[:, :3] != 0.0)  # the three free centres did move


@pytest.mark.parametrize("mode", ["lockstep", "cooperative", "joint"])
@pytest.mark.parametrize("symmetric", [False, True])
def test_antisymmetric_is_exact_in_every_mode(short_loop, mode, symmetric):
    res = tune(TuningSettings(**SMALL, mode=mode, symmetric=symmetric,
                              structure="antisymmetric"), loop=short_loop)
    _check_antisymmetric(res.centres)
    for best in res.best_per_cycle:  # every cycle's best too
        _check_antisymmetric(best)
    if symmetric:
        np.testing.assert_array_equal(res.centres[0], res.centres[1])
        np.testing.assert_array_equal(res.centres[2], res.centres[3])
    # the result is what the loop gives for exactly these centres
    np.testing.assert_array_equal(res.ise, short_loop.costs(res.centres).ise[0])


def test_antisymmetric_searches_three_centres_per_controller(short_loop):
    s = TuningSettings(**SMALL, structure="antisymmetric")
    assert s.free_centres.tolist() == [0, 1, 2] and s.mirrored_centres.tolist() == [6, 5, 4]
    assert TuningSettings(**SMALL).mirrored_centres.size == 0
    assert TuningSettings(**SMALL).free_centres.tolist() == list(range(7))
    # the budget is unchanged: FS + 2 FS per cycle simulations
    res = tune(s, loop=short_loop)
    assert res.stats["closed_loop_simulations"] == 4 + 2 * 2 * 4
    # fix_c4 is implied: the same run with it gives the same centres
    same = tune(TuningSettings(**SMALL, structure="antisymmetric", fix_c4=True), loop=short_loop)
    np.testing.assert_array_equal(same.centres, res.centres)


def test_free_structure_is_the_earlier_behaviour(short_loop):
    a = tune(TuningSettings(**SMALL, seed=5), loop=short_loop)
    b = tune(TuningSettings(**SMALL, seed=5, structure="free"), loop=short_loop)
    np.testing.assert_array_equal(a.centres, b.centres)
    anti = tune(TuningSettings(**SMALL, seed=5, structure="antisymmetric"), loop=short_loop)
    assert not np.array_equal(a.centres, anti.centres)


@pytest.mark.parametrize("kwargs,message", [
    (dict(structure="odd"), "structure"),
    (dict(structure="antisymmetric", bounds=(-100.0, 500.0)), "symmetric about 0"),
])
def test_bad_structure_settings_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TuningSettings(**kwargs)


def test_fingerprint_has_structure_only_when_not_free(short_loop):
    free = run_fingerprint(TuningSettings(**SMALL), short_loop)
    assert "structure" not in free["settings"]  # earlier versions' checkpoints stay valid
    anti = run_fingerprint(TuningSettings(**SMALL, structure="antisymmetric"), short_loop)
    assert anti["settings"]["structure"] == "antisymmetric"
    assert TuningSettings(structure="antisymmetric").to_dict()["structure"] == "antisymmetric"


@pytest.mark.parametrize("first,second,name", [
    ("free", "antisymmetric", "structure is 'antisymmetric' here but 'free' in the checkpoint"),
    ("antisymmetric", "free", "structure is 'free' here but 'antisymmetric' in the checkpoint"),
])
def test_resume_refuses_another_structure(short_loop, tmp_path, first, second, name):
    ck = tmp_path / CHECKPOINT_NAME
    tune(TuningSettings(**SMALL, structure=first), loop=short_loop, checkpoint=ck)
    with pytest.raises(ValueError, match="^resume refused") as info:
        tune(TuningSettings(**SMALL, structure=second), loop=short_loop, checkpoint=ck,
             resume=True)
    assert name in str(info.value)


def test_resume_of_antisymmetric_run_equals_uninterrupted(short_loop, tmp_path):
    s = TuningSettings(n_food=4, cycles=3, periods=0.5, seed=2, structure="antisymmetric")
    full = tune(s, loop=short_loop)
    ck = tmp_path / CHECKPOINT_NAME

    def stop(state, best):
        if state.cycle == 1:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune(s, loop=short_loop, checkpoint=ck, progress=stop)
    again = tune(s, loop=short_loop, checkpoint=ck, resume=True)
    np.testing.assert_array_equal(again.centres, full.centres)


def test_cli_writes_structure_in_the_result(tmp_path):
    from tuning.abc import main
    out = tmp_path / "anti"
    assert main(["--food-sources", "2", "--cycles", "1", "--horizon", "1.5", "--quiet",
                 "--no-pdf", "--structure", "antisymmetric", "--symmetric",
                 "--out", str(out)]) == 0
    data = json.loads((out / "abc_result.json").read_text())
    assert data["settings"]["structure"] == "antisymmetric" and data["settings"]["symmetric"]
    _check_antisymmetric(np.array(data["centres_table3_layout"]).T)


# --------------------------------------------------------------------------
# monotone centres (c1 <= ... <= c7): a sort of every candidate, off by default
# --------------------------------------------------------------------------
def test_monotone_sorts_every_candidate_and_keeps_antisymmetry():
    rng = np.random.default_rng(0)
    for structure in ("free", "antisymmetric"):
        plain = TuningSettings(structure=structure, symmetric=True)
        mono = TuningSettings(structure=structure, symmetric=True, monotone=True)
        free = rng.uniform(-500.0, 500.0, (6, len(plain.groups), len(plain.free_centres)))
        unsorted, ordered = expand_centres(plain, free), expand_centres(mono, free)
        assert np.any(np.diff(unsorted, axis=-1) < 0)  # the free search is not ordered
        assert np.all(np.diff(ordered, axis=-1) >= 0)
        np.testing.assert_array_equal(ordered, np.sort(unsorted, axis=-1))
        if structure == "antisymmetric":
            for c in ordered:
                _check_antisymmetric(c)


def test_monotone_is_off_by_default_and_absent_from_the_fingerprint(short_loop):
    assert not TuningSettings().monotone and not TuningSettings.main_job().monotone
    assert "monotone" not in run_fingerprint(TuningSettings(**SMALL), short_loop)["settings"]
    on = run_fingerprint(TuningSettings(**SMALL, monotone=True), short_loop)
    assert on["settings"]["monotone"] is True


@pytest.mark.parametrize("kwargs,message", [
    (dict(monotone=True, fix_c4=True), "not with fix_c4"),
    (dict(monotone=True, controller="lqr", mode="joint"), "nor with the LQR"),
    (dict(monotone=1), "monotone must be True or False"),
])
def test_bad_monotone_settings_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TuningSettings(**kwargs)


def test_monotone_works_offline_only():
    with pytest.raises(ValueError, match="monotone centres work offline only"):
        check_training(TuningSettings(monotone=True), "online")
    check_training(TuningSettings(monotone=True), "offline")


def test_a_monotone_run_gives_ordered_centres(short_loop):
    from tuning.abc import build_parser, settings_from_args
    parse = build_parser().parse_args
    assert not settings_from_args(parse([])).monotone
    assert settings_from_args(parse(["--monotone", "--literal"])).monotone
    res = tune(TuningSettings(n_food=2, cycles=1, periods=0.5, seed=1, monotone=True),
               loop=short_loop)
    for centres in [res.centres, *res.best_per_cycle]:
        assert np.all(np.diff(centres, axis=1) >= 0)
    assert len(np.unique(res.centres)) > 5  # they moved
    np.testing.assert_array_equal(res.ise, short_loop.costs(res.centres).ise[0])
