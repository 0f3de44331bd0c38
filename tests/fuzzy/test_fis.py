"""The .fis writer and reader (fuzzy/fis.py), checked by independent readers.

* fuzzylab (PyPI, a Python port of Octave's fuzzy-logic-toolkit) parses the
  files and evaluates them with its own membership functions, firing
  strengths, output sampling (``linspace(range, 101)``) and centroid.
  fuzzylab 0.13 implements only ``min`` implication and ``max``
  aggregation (a ``prod`` implication is silently not applied, ``sum``
  aggregation fails), so ``fuzzy.crosscheck.fuzzylab_octave_semantics`` supplies exactly
  those two branches, as
  Octave's toolkit writes them (``fuzzy_out *= degree``; ``sum``), and
  turns its one-element membership arrays into scalars (numpy 2.4 no longer
  does that on assignment).
* Octave's fuzzy-logic-toolkit itself, when ``octave-cli`` with the package
  is installed (``apt-get install octave-fuzzy-logic-toolkit``), else skipped.
"""

from __future__ import annotations

import importlib
import inspect
import shutil
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

from fuzzy import FuzzySettings, mamdani_function
from model.controllers.abcf import TABLE3
from fuzzy.crosscheck import fuzzylab_octave_semantics
from fuzzy.fis import FIS_NUM_POINTS, check_exportable, fis_text, output_layout
from fuzzy.fis_reader import FisWarning, parse_fis, read_fis
from fuzzy.rules import RULE_TABLE

CENTRES = TABLE3[2]  # controller 3: the widest range of Table 3
GAINS = (50.0, 5.0)
UNSORTED = np.array([40.0, -310.0, 12.5, 0.0, -7.25, 260.0, -99.0])


def _grid(gains, n=15, reach=1.6):
    """Inputs over +-reach times the range, so saturation is included."""
    e = np.linspace(-reach / gains[0], reach / gains[0], n)
    de = np.linspace(-reach / gains[1], reach / gains[1], n)
    return np.array([(a, b) for a in e for b in de])


def _ours(centres, gains, points, settings=None):
    f = mamdani_function(settings=settings or FuzzySettings())
    return np.array([float(f(a, b, centres, gains)) for a, b in points])


@pytest.fixture
def fuzzylab_evalfis():
    """fuzzylab's evalfis with Octave's prod implication and sum aggregation."""
    pytest.importorskip("fuzzylab")
    with fuzzylab_octave_semantics() as functions:
        yield functions


@pytest.mark.parametrize("and_op", ["prod", "min"])
@pytest.mark.parametrize("centres", [CENTRES, UNSORTED, np.zeros(7)], ids=["table3", "unsorted",
                                                                           "zero"])
def test_fuzzylab_evaluates_the_file_as_our_controller(tmp_path, fuzzylab_evalfis, and_op,
                                                       centres):
    evalfis, readfis = fuzzylab_evalfis
    settings = FuzzySettings(and_op=and_op)
    gains = (37.0, 3.3)
    path = tmp_path / "c.fis"
    path.write_text(fis_text(centres, gains, settings, name="c"))
    fis = readfis(str(path))
    assert (fis.AndMethod, fis.ImplicationMethod, fis.AggregationMethod) == (and_op, "prod", "sum")
    points = _grid(gains)
    theirs = np.array([float(evalfis(fis, p)) for p in points])
    ours = _ours(centres, gains, points, settings)
    assert np.max(np.abs(theirs - ours)) <= 1e-9
    if np.ptp(centres) > 0:  # and it is not a constant that could pass by accident
        assert np.ptp(ours) > 100


def test_the_exactness_depends_on_the_layout(tmp_path, fuzzylab_evalfis):
    """Same file with 100 instead of 101 samples (w no longer a multiple of h): off by > 1e-3 N."""
    evalfis, readfis = fuzzylab_evalfis
    path = tmp_path / "c.fis"
    path.write_text(fis_text(CENTRES, GAINS))
    fis = readfis(str(path))
    points = _grid(GAINS, n=7, reach=0.9)
    ours = _ours(CENTRES, GAINS, points)
    exact = np.array([float(evalfis(fis, p)) for p in points])
    off = np.array([float(evalfis(fis, p, num_points=100)) for p in points])
    assert np.max(np.abs(exact - ours)) <= 1e-9
    assert np.max(np.abs(off - ours)) > 1e-3


def test_trimf_end_sets_are_exact_inside_the_range_only(tmp_path, fuzzylab_evalfis):
    evalfis, readfis = fuzzylab_evalfis
    path = tmp_path / "c.fis"
    path.write_text(fis_text(CENTRES, GAINS, end_sets="trimf"))
    fis = readfis(str(path))
    inside = _grid(GAINS, n=9, reach=1.0)
    theirs = np.array([float(evalfis(fis, p)) for p in inside])
    assert np.max(np.abs(theirs - _ours(CENTRES, GAINS, inside))) <= 1e-9
    # beyond 4/3 of the range no rule fires in the toolbox (0/0); ours saturates
    far = np.array([[1.5 / GAINS[0], 0.0]])
    with np.errstate(all="ignore"):
        beyond = float(evalfis(fis, far[0]))
    assert not abs(beyond - _ours(CENTRES, GAINS, far)[0]) <= 1e-6
    # between 1 and 4/3 PB falls below 1: with min AND that changes the output (with product
    # AND and one input beyond, the common factor cancels in the centroid)
    path.write_text(fis_text(CENTRES, GAINS, FuzzySettings(and_op="min"), end_sets="trimf"))
    fis = readfis(str(path))
    near = np.array([[1.2 / GAINS[0], -0.4 / GAINS[1]]])  # PB 0.4; NM 0.2, NS 0.8
    ours = _ours(CENTRES, GAINS, near, FuzzySettings(and_op="min"))[0]
    assert abs(float(evalfis(fis, near[0])) - ours) > 1e-3


def test_layout_makes_half_width_a_multiple_of_the_spacing():
    lay = output_layout(CENTRES)
    lo, hi = lay.range
    assert lo == -hi and lay.num_points == FIS_NUM_POINTS
    x = np.linspace(lo, hi, FIS_NUM_POINTS)
    assert np.isclose(x[1] - x[0], lay.step)
    assert lay.half_width / lay.step == pytest.approx(5.0, abs=1e-12)
    assert np.max(np.abs(CENTRES)) + lay.half_width <= hi
    assert hi == 260.0  # 226.07 / (1 - 2 * 5 / 100) = 251.2, rounded up to two digits
    assert output_layout(np.zeros(7)).range == (-1.0, 1.0)
    # independent check: sampled centroid of a sum of scaled triangles at random centres
    rng = np.random.default_rng(0)
    for _ in range(200):
        b = rng.uniform(lo + lay.half_width, hi - lay.half_width, 4)
        a = rng.uniform(0.0, 1.0, 4)
        f = sum(ai * np.maximum(0.0, 1.0 - np.abs(x - bi) / lay.half_width) for ai, bi in zip(a, b))
        assert (x * f).sum() / f.sum() == pytest.approx((a * b).sum() / a.sum(), abs=1e-10)


def test_round_trip(tmp_path):
    path = tmp_path / "c.fis"
    path.write_text(fis_text(UNSORTED, (41.0, 7.0), FuzzySettings(and_op="min"), name="mine"))
    c = read_fis(path)
    assert c.centres == tuple(UNSORTED)
    assert c.gain_e == pytest.approx(41.0, rel=1e-15) and c.gain_de == pytest.approx(7.0, rel=1e-15)
    assert c.settings == FuzzySettings(and_op="min") and c.name == "mine"
    assert c.end_sets == "trapmf"


def test_rules_are_table1():
    text = fis_text(CENTRES, GAINS)
    rules = text.split("[Rules]\n")[1].splitlines()
    assert len(rules) == 49
    for line in rules:
        i, j = (int(v) for v in line.split(",")[0].split())
        k = int(line.split(",")[1].split("(")[0])
        assert k - 1 == RULE_TABLE[i - 1][j - 1]


@pytest.mark.parametrize("settings", [FuzzySettings(implication="min"), FuzzySettings(defuzz="mom")])
def test_inexact_settings_are_refused(settings):
    with pytest.raises(ValueError, match="cannot hold this controller exactly"):
        check_exportable(settings)
    with pytest.raises(ValueError, match="cannot hold"):
        fis_text(CENTRES, GAINS, settings)


def _edit(text, old, new):
    assert old in text
    return text.replace(old, new, 1)


BASE = fis_text(CENTRES, GAINS)


@pytest.mark.parametrize("old,new,message", [
    ("Type='mamdani'", "Type='sugeno'", "only Mamdani"),
    ("ImpMethod='prod'", "ImpMethod='min'", "ImpMethod 'min'"),
    ("AggMethod='sum'", "AggMethod='max'", "AggMethod 'max'"),
    ("DefuzzMethod='centroid'", "DefuzzMethod='mom'", "DefuzzMethod 'mom'"),
    ("AndMethod='prod'", "AndMethod='probor'", "AndMethod 'probor'"),
    ("MF4='ZE':'trimf',[-0.006666666666666667 0 0.006666666666666667]",
     "MF4='ZE':'gaussmf',[0.003 0]", "expected trimf sets"),
    ("MF4='ZE':'trimf',[-0.006666666666666667 0 0.006666666666666667]",
     "MF4='ZE':'trimf',[-0.006 0 0.006666666666666667]", "evenly spaced"),
    ("1 1, 2 (1) : 1", "1 1, 3 (1) : 1", "not our rule table"),
    ("1 1, 2 (1) : 1", "1 1, 2 (0.5) : 1", "only weight 1"),
    ("1 1, 2 (1) : 1", "1 1, 2 (1) : 2", "only weight 1"),
    ("1 1, 2 (1) : 1", "1 -1, 2 (1) : 1", "1..7"),
    ("1 1, 2 (1) : 1", "1 2, 3 (1) : 1", "two rules"),
    ("NumInputs=2", "NumInputs=3", "2 inputs"),
])
def test_foreign_files_are_refused_with_one_line(old, new, message):
    with pytest.raises(ValueError, match=message) as err:
        parse_fis(_edit(BASE, old, new), "x.fis")
    assert "\n" not in str(err.value) and str(err.value).startswith("x.fis: ")


def test_output_sets_must_be_symmetric_of_one_width():
    lines = BASE.splitlines()
    i = lines.index("[Output1]") + 6  # Name, Range, NumMFs, MF1, MF2, then MF3
    lines[i] = "MF3='NS':'trimf',[-250 -226.0205 -200]"
    with pytest.raises(ValueError, match="symmetric triangles"):
        parse_fis("\n".join(lines))


def test_matlab_style_trimf_ends_are_read_with_a_warning():
    with pytest.warns(FisWarning, match="beyond"):
        c = parse_fis(fis_text(CENTRES, GAINS, end_sets="trimf"))
    assert c.end_sets == "trimf" and c.centres == tuple(CENTRES)


def test_inexact_output_sampling_is_read_with_a_warning():
    text = _edit(BASE, "Range=[-260 260]", "Range=[-270 270]")
    with pytest.warns(FisWarning, match="inexactly"):
        parse_fis(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parse_fis(BASE)


def test_read_fis_refuses_missing_and_binary(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        read_fis(tmp_path / "none.fis")
    (tmp_path / "b.fis").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ValueError, match="not a text file"):
        read_fis(tmp_path / "b.fis")


def test_public_functions_document_their_parameters():
    mod = importlib.import_module("fuzzy.fis")
    for name in mod.__all__:
        obj = getattr(mod, name)
        if inspect.isfunction(obj):
            doc = inspect.getdoc(obj) or ""
            assert "Returns" in doc, name
            for p in inspect.signature(obj).parameters:
                assert f"{p} :" in doc, f"{name}: {p} undocumented"


# ---------------------------------------------------------------------------
# Octave's fuzzy-logic-toolkit (optional)
# ---------------------------------------------------------------------------
def _octave_toolkit() -> Path | None:
    if shutil.which("octave-cli") is None:
        return None
    found = sorted(Path("/usr/share/octave/packages").glob("fuzzy-logic-toolkit-*/private"))
    return found[-1] if found else None


@pytest.mark.skipif(_octave_toolkit() is None, reason="octave-cli with fuzzy-logic-toolkit "
                                                       "not installed")
def test_octave_toolkit_evaluates_the_file_as_our_controller(tmp_path):
    """Octave's own evalfis (trapz centroid, its trapmf formula) on 49 points, saturation
    included; its public evalfis refuses inputs outside the range, so the private one is
    called for those, the same computation without the range check."""
    private = _octave_toolkit()
    gains = (50.0, 5.0)
    (tmp_path / "c.fis").write_text(fis_text(  # as exported: % comments, units in the names
        CENTRES, gains, name="c", variable_names=("e_m", "de_m_per_s", "u_N"),
        description=["units: e [m], de [m/s], u [N]; F_d = u"]))
    points = _grid(gains, n=7, reach=1.5)
    np.savetxt(tmp_path / "in.txt", points, fmt="%.17g")
    script = (f"pkg load fuzzy-logic-toolkit; fis = readfis('c.fis'); x = load('in.txt'); "
              f"here = pwd(); cd('{private}'); y = evalfis_private(x, fis); cd(here); "
              f"fid = fopen('out.txt', 'w'); fprintf(fid, '%.17g\\n', y); fclose(fid);")
    subprocess.run(["octave-cli", "--no-window-system", "--eval", script], cwd=tmp_path,
                   check=True, capture_output=True, timeout=300)
    theirs = np.loadtxt(tmp_path / "out.txt")
    assert theirs.shape == (len(points),)
    assert np.max(np.abs(theirs - _ours(CENTRES, gains, points))) <= 1e-9
