"""Tests of model.evaluation.comfort: ISO 2631-1 weightings and comfort measures."""

from __future__ import annotations

import inspect
import re
import warnings

import numpy as np
import pytest
from scipy import signal

from model.evaluation import comfort
from model.evaluation.comfort import (comfort_label, discrete_weighting_response, total_value, vdv,
                                      weight_signal, weighted_rms, weighting_parameters,
                                      weighting_response, weighting_tf)
from model.verification.comfort import ISO2631_FREQUENCIES, ISO2631_TABLE3

# ISO 2631-1:1997 Table 3 (the check's reference values; the module computes the filters).
TABLE3_FREQ = np.array(ISO2631_FREQUENCIES)
TABLE3_WK = np.array(ISO2631_TABLE3["Wk"])
TABLE3_WD = np.array(ISO2631_TABLE3["Wd"])

# Table values are rounded to 3 significant figures (up to 0.5 % for 0.100);
# 1 % leaves room for that rounding (the measured agreement: docs/comfort.md).
TABLE_RTOL = 0.01
# Discrete filter against the analog magnitude at dt = 1 ms, 0.5-80 Hz, on sines
# (the measured errors: docs/comfort.md); asserted with margin.
DISCRETE_RTOL = 1e-3
DT = 1e-3


def _table_cases():
    for f, w in zip(TABLE3_FREQ, TABLE3_WK):
        yield pytest.param("Wk", f, w, id=f"Wk-{f:g}Hz")
    for f, w in zip(TABLE3_FREQ, TABLE3_WD):
        if f == 10.0:
            continue  # printed value inconsistent with its neighbours, see below
        yield pytest.param("Wd", f, w, id=f"Wd-{f:g}Hz")


@pytest.mark.parametrize(("name", "f", "expected"), list(_table_cases()))
def test_magnitude_matches_iso_table3(name, f, expected):
    assert abs(weighting_response(name, f)) == pytest.approx(expected, rel=TABLE_RTOL)


def test_wd_10hz_table_entry_is_the_outlier():
    """Table 3 prints 0.212 for Wd at 10 Hz, 5 % above the Annex A filter.

    Its own neighbours (0.253 at 8 Hz, 0.161 at 12.5 Hz, a half-octave-step
    geometric mean since 10 Hz lies midway in log f) predict 0.2018, and the
    filter gives 0.2017: the entry, not the filter, is off.
    """
    computed = abs(weighting_response("Wd", 10.0))
    from_neighbours = np.sqrt(0.253 * 0.161)
    assert computed == pytest.approx(from_neighbours, rel=2e-3)
    assert computed == pytest.approx(0.2017, abs=1e-4)
    assert abs(computed / 0.212 - 1) > 0.04


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_tf_polynomials_agree_with_factored_response(name):
    num, den = weighting_tf(name)
    f = np.geomspace(0.05, 400, 60)
    _, h = signal.freqs(num, den, worN=2 * np.pi * f)
    np.testing.assert_allclose(h, weighting_response(name, f), rtol=1e-9)
    assert len(den) - 1 == (8 if name == "Wk" else 6)
    assert len(num) < len(den) - 1  # strictly proper, as impulse invariance needs


def test_structural_limits():
    # DC zero of the high-pass; far below f5 the upward step of Wk is
    # (f5/f6)^2, the only factor Wk and Wd do not share there.
    assert abs(weighting_response("Wk", 0.0)) == 0.0
    p = weighting_parameters("Wk")
    lf = 0.05
    ratio = abs(weighting_response("Wk", lf)) / abs(weighting_response("Wd", lf))
    assert ratio == pytest.approx((p.f5 / p.f6) ** 2, rel=0.01)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_discrete_response_error_at_1ms(name):
    f = np.geomspace(0.5, 80, 400)
    err = np.abs(discrete_weighting_response(name, f, DT)) / np.abs(weighting_response(name, f)) - 1
    assert np.max(np.abs(err)) < 3e-4
    assert abs(discrete_weighting_response(name, 0.0, DT)) < 1e-12


SINE_FREQS = [0.5, 1.0, 2.5, 5.0, 10.0, 20.0, 40.0, 63.0, 80.0]


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_sine_steady_state_gain_equals_analog(name):
    settle, span = 10.0, 10.0  # 10 s settles the 0.4 Hz high-pass to ~1e-8
    t = np.arange(int(round((settle + span) / DT))) * DT
    n_tail = int(round(span / DT))
    for f in SINE_FREQS:
        x = np.sin(2 * np.pi * f * t)
        y = weight_signal(x, DT, name)
        gain = np.sqrt(np.mean(y[-n_tail:] ** 2) / np.mean(x[-n_tail:] ** 2))
        assert gain == pytest.approx(abs(weighting_response(name, f)), rel=DISCRETE_RTOL), f


@pytest.mark.parametrize(
    ("name", "f"), [("Wk", 1.0), ("Wk", 6.3), ("Wk", 31.5), ("Wd", 1.0), ("Wd", 8.0)]
)
def test_weighted_rms_and_vdv_of_unit_sine(name, f):
    settle, span = 10.0, 8.0
    t = np.arange(int(round((settle + span) / DT))) * DT
    acc = np.sin(2 * np.pi * f * t)  # amplitude 1 m/s^2
    w = abs(weighting_response(name, f))
    assert weighted_rms(acc, DT, name, settle_time=settle) == pytest.approx(
        w / np.sqrt(2), rel=DISCRETE_RTOL
    )
    # int_0^T sin^4 = 3T/8 over whole periods
    assert vdv(acc, DT, name, settle_time=settle) == pytest.approx(
        w * (3 * span / 8) ** 0.25, rel=DISCRETE_RTOL
    )


def test_constant_offset_is_removed():
    acc = np.full(20000, 9.81)  # gravity left in the signal
    y = weight_signal(acc, DT, "Wk")
    assert np.max(np.abs(y[-5000:])) < 1e-6


def test_output_length_and_default_weighting():
    acc = np.random.default_rng(0).normal(size=3000)
    np.testing.assert_array_equal(weight_signal(acc, DT), weight_signal(acc, DT, "Wk"))
    assert weight_signal(acc, DT, "Wd").shape == acc.shape


# ---- validation -------------------------------------------------------------


def test_unknown_weighting_lists_valid_names():
    with pytest.raises(ValueError, match=r"unknown weighting 'Wz'.*'Wk', 'Wd'"):
        weighting_response("Wz", 1.0)
    with pytest.raises(ValueError, match="unknown weighting"):
        weight_signal(np.zeros(10), DT, "wk")
    with pytest.raises(ValueError, match="unknown weighting"):
        weighting_tf("Wb")


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_sample_names_index_and_time(bad):
    acc = np.zeros(1000)
    acc[250] = bad
    acc[700] = bad
    with pytest.raises(ValueError, match=r"index 250 \(t = 0\.25 s\).*2 bad sample"):
        weight_signal(acc, DT)
    with pytest.raises(ValueError, match="index 250"):
        weighted_rms(acc, DT)


@pytest.mark.parametrize("dt", [0.0, -1e-3, np.nan, np.inf])
def test_bad_dt_rejected(dt):
    with pytest.raises(ValueError, match="time step dt must be (positive|finite)"):
        weight_signal(np.zeros(10), dt)


def test_short_or_malformed_signal_rejected():
    with pytest.raises(ValueError, match="too short.*at least 2 samples, got 1"):
        weight_signal(np.zeros(1), DT)
    with pytest.raises(ValueError, match="1-D"):
        weight_signal(np.zeros((10, 2)), DT)
    with pytest.raises(ValueError, match="too short for settle_time = 5 s"):
        weighted_rms(np.zeros(1000), DT, settle_time=5.0)
    with pytest.raises(ValueError, match="settle_time must be non-negative"):
        vdv(np.zeros(1000), DT, settle_time=-1.0)


def test_bad_frequencies_rejected():
    with pytest.raises(ValueError, match="non-negative, got -1"):
        weighting_response("Wk", [1.0, -1.0])


def test_coarse_dt_warns():
    with pytest.warns(UserWarning, match="coarse"):
        weight_signal(np.zeros(100), 5e-3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        weight_signal(np.zeros(100), DT)


# ---- comfort ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("a_w", "label"),
    [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.55, "a little uncomfortable / fairly uncomfortable"),
        (0.7, "fairly uncomfortable"),
        (1.3, "uncomfortable / very uncomfortable"),
        (2.2, "very uncomfortable / extremely uncomfortable"),
        (3.0, "extremely uncomfortable"),
    ],
)
def test_comfort_label_annex_c(a_w, label):
    assert comfort_label(a_w) == label


def test_comfort_label_and_total_value_validation():
    with pytest.raises(ValueError, match="non-negative"):
        comfort_label(-0.1)
    with pytest.raises(ValueError, match="a_w must be finite"):
        comfort_label(float("nan"))
    assert total_value(0.3, 0.4, 1.2) == pytest.approx(1.3)
    assert total_value(1.0, 1.0, 1.0, k=(1.4, 1.4, 1.0)) == pytest.approx(np.sqrt(4.92))
    with pytest.raises(ValueError, match="a_wy"):
        total_value(0.1, -0.1, 0.1)


# ---- documentation ----------------------------------------------------------


def test_public_functions_document_every_parameter():
    for name in comfort.__all__:
        obj = getattr(comfort, name)
        if not inspect.isfunction(obj):
            continue
        doc = inspect.getdoc(obj) or ""
        assert "Returns" in doc, name
        section = doc.split("Parameters\n----------", 1)[-1].split("Returns\n-------", 1)[0]
        documented = set()
        for line in section.splitlines():
            m = re.match(r"^(\w+(?:, \w+)*) :", line)
            if m:
                documented.update(p.strip() for p in m.group(1).split(","))
        for p in inspect.signature(obj).parameters:
            assert p in documented, f"{name}: parameter {p!r} undocumented"
