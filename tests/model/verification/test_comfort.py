"""Tests of model.verification.comfort: the agreement with Table 3, the
discretisations against independent forms (the hold's sinc droop, scipy's bilinear), the
error against the step and the start-up time constant."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from model.evaluation.comfort import discrete_weighting_response, weighting_tf
from model.verification.comfort import (DISCRETISATIONS, ISO2631_FREQUENCIES, ISO2631_TABLE3,
                                        dc_leak, discretised_response, errors_against_dt,
                                        startup_time_constant, table_agreement, wd_10hz_entry,
                                        worst_error)


def test_the_table_has_23_bands_and_the_agreement_leaves_out_the_outlier():
    assert len(ISO2631_FREQUENCIES) == len(ISO2631_TABLE3["Wk"]) == len(ISO2631_TABLE3["Wd"]) == 23
    wk, wd = table_agreement("Wk"), table_agreement("Wd")
    assert (wk["bands"], wd["bands"]) == (23, 22)
    for a in (wk, wd):
        assert abs(a["worst"]["deviation"]) < 0.01            # the 3-figure rounding and margin
        assert a["rms_deviation"] <= abs(a["worst"]["deviation"])
        assert a["worst"]["computed"] / a["worst"]["table"] - 1 == a["worst"]["deviation"]


def test_the_wd_10hz_entry_is_off_and_its_neighbours_agree_with_the_filter():
    e = wd_10hz_entry()
    assert e["table"] == 0.212 and e["deviation"] < -0.04
    assert e["neighbours"] == pytest.approx(e["computed"], rel=2e-3)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_the_holds_err_by_their_sinc_droop(name):
    """ZOH droops by sinc(f dt), linear interpolation (FOH) by sinc^2 at the top of the band."""
    f, dt = 80.0, 1e-3
    zoh, foh = (worst_error(name, m, dt) for m in ("zoh", "foh"))
    assert zoh["frequency_hz"] == foh["frequency_hz"] == pytest.approx(f)
    assert zoh["error"] == pytest.approx(1 - np.sinc(f * dt), rel=0.02)
    assert foh["error"] == pytest.approx(1 - np.sinc(f * dt) ** 2, rel=0.02)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_the_bilinear_transform_is_scipys_and_the_filter_used_is_best(name):
    # the expanded polynomials of scipy.signal.bilinear lose digits (1e-3 below a few Hz)
    f, dt = np.geomspace(5, 80, 50), 1e-3
    b, a = signal.bilinear(*weighting_tf(name), fs=1 / dt)
    np.testing.assert_allclose(discretised_response(name, "bilinear", f, dt),
                               signal.freqz(b, a, worN=f, fs=1 / dt)[1], rtol=1e-4)
    np.testing.assert_array_equal(discretised_response(name, "impulse_invariance", f, dt),
                                  discrete_weighting_response(name, f, dt))
    errors = {m: worst_error(name, m, dt)["error"] for m in DISCRETISATIONS}
    assert errors["bilinear"] > errors["bilinear_prewarped"] > errors["impulse_invariance"]
    assert errors["impulse_invariance"] < 3e-4 < min(v for m, v in errors.items()
                                                     if m != "impulse_invariance")
    with pytest.raises(ValueError, match="unknown discretisation 'tustin'"):
        discretised_response(name, "tustin", f, dt)


def test_the_error_grows_with_the_step_and_the_band():
    rows = errors_against_dt((0.5e-3, 1e-3, 2e-3), ((0.5, 20.0), (0.5, 80.0)))
    for name in ("Wk", "Wd"):
        narrow = [r["errors"][0][name] for r in rows]
        wide = [r["errors"][1][name] for r in rows]
        assert narrow == sorted(narrow) and wide == sorted(wide)
        assert all(n <= w for n, w in zip(narrow, wide))


def test_the_dc_leak_is_what_the_correction_cancels():
    for name in ("Wk", "Wd"):
        assert 0.0 < dc_leak(name, 1e-3) < 1e-3
        assert dc_leak(name, 0.5e-3) < dc_leak(name, 1e-3)
        assert abs(discrete_weighting_response(name, 0.0, 1e-3)) < 1e-12


def test_the_startup_time_constant_is_the_butterworth_high_pass():
    tau = math.sqrt(2) / (2 * math.pi * 0.4)
    assert startup_time_constant("Wk") == pytest.approx(tau, rel=1e-9)
    assert startup_time_constant("Wd") == pytest.approx(tau, rel=1e-9)
