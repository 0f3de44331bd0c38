"""Checks of the ISO 2631-1 weightings (docs/comfort.md): the analog weightings against
the standard's Table 3, the discrete filter of :func:`model.evaluation.comfort.weight_signal`
against the usual discretisations and against the step, and its start-up transient.

:func:`comfort_checks` gathers them as plain JSON (``python -m model.verification comfort``);
``tests/model/evaluation/test_comfort.py`` asserts bounds on the same functions and the
table. The table is the standard's, kept here as the reference of the check:
:mod:`model.evaluation.comfort` computes the weightings from Annex A and holds no table.
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import Any, Mapping, Sequence

import numpy as np

from model.evaluation.comfort import (WEIGHTINGS, discrete_weighting_response,
                                      weighting_parameters, weighting_response,
                                      weighting_sections, weighting_tf)
from model.workbench.validation import require_int, require_positive

__all__ = ["ISO2631_FREQUENCIES", "ISO2631_TABLE3", "ISO2631_OUTLIERS", "DISCRETISATION_BAND",
           "BAND_POINTS", "DISCRETISATIONS", "ERROR_STEPS", "ERROR_BANDS", "table_agreement",
           "wd_10hz_entry",           "discretised_response", "worst_error", "discretisation_errors", "errors_against_dt",
           "dc_leak", "startup_time_constant", "comfort_checks"]

ISO2631_FREQUENCIES = (0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0,
                       10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0)
"""Nominal one-third-octave centre frequencies of ISO 2631-1:1997 Table 3 [Hz]."""

ISO2631_TABLE3: Mapping[str, tuple[float, ...]] = MappingProxyType({
    "Wk": tuple(x / 1000 for x in (418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039,
                                   1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186,
                                   132)),
    "Wd": tuple(x / 1000 for x in (853, 944, 992, 1011, 1008, 968, 890, 776, 642, 512, 409,
                                   323, 253, 212, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5,
                                   21.1))})
"""The weighting factors of ISO 2631-1:1997 Table 3 [-] (printed x 1000 to 3 significant
figures), at :data:`ISO2631_FREQUENCIES`."""

ISO2631_OUTLIERS: Mapping[str, tuple[float, ...]] = MappingProxyType({"Wk": (), "Wd": (10.0,)})
"""Entries left out of the agreement [Hz]: Wd at 10 Hz disagrees with its neighbours
(:func:`wd_10hz_entry`)."""

DISCRETISATION_BAND = (0.5, 80.0)
"""The band of Table 3 over which discretisations are compared [Hz]."""

BAND_POINTS = 400
"""Log-spaced frequencies of a band at which errors are evaluated."""

DISCRETISATIONS = ("bilinear", "bilinear_prewarped", "foh", "zoh", "impulse_invariance")
"""The discretisations compared: the bilinear transform of the whole system, per section
pre-warped at each section's own corner (``f1``, ``f2``, ``f4``, ``f6``), first- and
zero-order hold, and the impulse invariance with DC correction that ``weight_signal`` runs."""

ERROR_STEPS = (0.5e-3, 1e-3, 2e-3, 2.5e-3, 4e-3, 5e-3)
"""Steps of the error table [s]."""

ERROR_BANDS = ((0.5, 20.0), (0.5, 80.0))
"""Bands of the error table [Hz]."""


def table_agreement(name: str) -> dict[str, Any]:
    """The analog modulus against Table 3, outliers left out.

    Parameters
    ----------
    name : str
        ``"Wk"`` or ``"Wd"``.

    Returns
    -------
    dict
        ``bands`` (count compared), ``worst`` (``frequency_hz``, ``computed``, ``table``,
        ``deviation``: ``computed / table - 1`` [-], the largest in modulus) and
        ``rms_deviation`` [-].
    """
    skip = ISO2631_OUTLIERS[name]
    pairs = [(f, w) for f, w in zip(ISO2631_FREQUENCIES, ISO2631_TABLE3[name]) if f not in skip]
    f = np.array([p[0] for p in pairs])
    table = np.array([p[1] for p in pairs])
    computed = np.abs(weighting_response(name, f))
    dev = computed / table - 1.0
    i = int(np.argmax(np.abs(dev)))
    return {"bands": int(f.size),
            "worst": {"frequency_hz": float(f[i]), "computed": float(computed[i]),
                      "table": float(table[i]), "deviation": float(dev[i])},
            "rms_deviation": float(np.sqrt(np.mean(dev**2)))}


def wd_10hz_entry() -> dict[str, float]:
    """Table 3's Wd at 10 Hz against the filter and the entry's neighbours.

    Returns
    -------
    dict
        ``table`` (printed), ``computed`` (the Annex A filter), ``deviation``
        (``computed / table - 1`` [-]) and ``neighbours`` (the log-log midpoint
        ``sqrt(W(8 Hz) W(12.5 Hz))`` of the printed neighbours) [-].
    """
    freqs, values = ISO2631_FREQUENCIES, ISO2631_TABLE3["Wd"]
    i = freqs.index(10.0)
    computed = float(abs(weighting_response("Wd", 10.0)))
    return {"table": values[i], "computed": computed, "deviation": computed / values[i] - 1.0,
            "neighbours": math.sqrt(values[i - 1] * values[i + 1])}


def _band(band: Sequence[float], points: int) -> np.ndarray:
    lo, hi = (require_positive("band limit", b, "Hz") for b in band)
    return np.geomspace(lo, hi, require_int("points", points, 2))


def discretised_response(name: str, method: str, f: Any, dt: float) -> np.ndarray:
    """Frequency response of the weighting discretised by ``method``.

    Parameters
    ----------
    name : str
        ``"Wk"`` or ``"Wd"``.
    method : str
        One of :data:`DISCRETISATIONS`.
    f : array_like
        Frequencies [Hz], below the Nyquist frequency ``1/(2 dt)``.
    dt : float
        Step [s].

    Returns
    -------
    numpy.ndarray
        ``H(exp(j 2 pi f dt))`` [-], complex.
    """
    import warnings

    from scipy import signal

    f = np.asarray(f, dtype=float)
    dt = require_positive("dt", dt, "s")
    if method == "impulse_invariance":
        return discrete_weighting_response(name, f, dt)
    with warnings.catch_warnings():
        # scipy's note on the expanded polynomials of tf2ss / tf2zpk; the errors are
        # evaluated from poles and zeros (or per section), which keep their digits
        warnings.simplefilter("ignore", signal.BadCoefficients)
        return _discretised(signal, name, method, f, dt)


def _discretised(signal: Any, name: str, method: str, f: np.ndarray, dt: float) -> np.ndarray:
    fs = 1.0 / dt
    num, den = weighting_tf(name)
    if method == "bilinear":
        z, p, k = signal.bilinear_zpk(*signal.tf2zpk(num, den), fs)
        return signal.freqz_zpk(z, p, k, worN=f, fs=fs)[1]
    if method == "bilinear_prewarped":
        p = weighting_parameters(name)
        corners = (p.f1, p.f2, p.f4) + ((p.f6,) if p.has_step else ())
        h = np.ones(f.shape, dtype=complex)
        for (b, a), corner in zip(weighting_sections(name), corners):
            w = 2.0 * math.pi * corner
            bd, ad = signal.bilinear(b, a, w / (2.0 * math.tan(w * dt / 2.0)))
            h = h * signal.freqz(bd, ad, worN=f, fs=fs)[1]
        return h
    if method in ("foh", "zoh"):
        a, b, c, d, _ = signal.cont2discrete(signal.tf2ss(num, den), dt, method=method)
        z, p, k = signal.ss2zpk(a, b, c, d)
        return signal.freqz_zpk(z, p, k, worN=f, fs=fs)[1]
    raise ValueError(f"unknown discretisation {method!r}; the discretisations are "
                     f"{', '.join(DISCRETISATIONS)}")


def worst_error(name: str, method: str, dt: float,
                band: Sequence[float] = DISCRETISATION_BAND, points: int = BAND_POINTS
                ) -> dict[str, float]:
    """Worst magnitude error ``| |H| / |W| - 1 |`` of a discretisation over a band.

    Parameters
    ----------
    name : str
        ``"Wk"`` or ``"Wd"``.
    method : str
        One of :data:`DISCRETISATIONS`.
    dt : float
        Step [s].
    band : (float, float)
        Band [Hz].
    points : int
        Log-spaced frequencies evaluated.

    Returns
    -------
    dict
        ``error`` [-] and ``frequency_hz`` where it is largest.
    """
    f = _band(band, points)
    err = np.abs(np.abs(discretised_response(name, method, f, dt))
                 / np.abs(weighting_response(name, f)) - 1.0)
    i = int(np.argmax(err))
    return {"error": float(err[i]), "frequency_hz": float(f[i])}


def discretisation_errors(dt: float = 1e-3) -> dict[str, dict[str, dict[str, float]]]:
    """:func:`worst_error` over :data:`DISCRETISATION_BAND` of every discretisation and
    weighting.

    Parameters
    ----------
    dt : float
        Step [s].

    Returns
    -------
    dict
        ``[method][name]`` -> :func:`worst_error`.
    """
    return {m: {n: worst_error(n, m, dt) for n in WEIGHTINGS} for m in DISCRETISATIONS}


def errors_against_dt(steps: Sequence[float] = ERROR_STEPS,
                      bands: Sequence[Sequence[float]] = ERROR_BANDS) -> list[dict[str, Any]]:
    """The worst error of the filter used (impulse invariance) against the step.

    Parameters
    ----------
    steps : sequence of float
        Steps [s].
    bands : sequence of (float, float)
        Bands [Hz].

    Returns
    -------
    list of dict
        Per step: ``dt_s`` and ``errors``, a list per band of ``{"band": [lo, hi],
        "Wk": error, "Wd": error}`` [-].
    """
    return [{"dt_s": float(dt),
             "errors": [{"band": [float(b) for b in band],
                         **{n: worst_error(n, "impulse_invariance", dt, band)["error"]
                            for n in WEIGHTINGS}} for band in bands]} for dt in steps]


def dc_leak(name: str, dt: float = 1e-3) -> float:
    """DC gain of the impulse-invariant weighting without its correction.

    The partial fractions ``r_i / (s - p_i)`` of the analog weighting
    (``scipy.signal.residue``) become ``dt r_i / (1 - exp(p_i dt) z^-1)``; their sum at
    ``z = 1`` is what :func:`model.evaluation.comfort.weight_signal`'s feedthrough cancels.

    Parameters
    ----------
    name : str
        ``"Wk"`` or ``"Wd"``.
    dt : float
        Step [s].

    Returns
    -------
    float
        ``|sum_i dt r_i / (1 - exp(p_i dt))|`` [-] (the analog weighting's is 0).
    """
    from scipy import signal

    r, p, _ = signal.residue(*weighting_tf(name))
    dt = require_positive("dt", dt, "s")
    return float(abs(np.sum(dt * r / (1.0 - np.exp(p * dt)))))


def startup_time_constant(name: str = "Wk") -> float:
    """Time constant of the slowest pole of a weighting: the start-up transient's decay.

    Parameters
    ----------
    name : str
        ``"Wk"`` or ``"Wd"``.

    Returns
    -------
    float
        ``1 / min_i |Re p_i|`` [s] over the poles of :func:`weighting_tf`.
    """
    return float(1.0 / np.min(np.abs(np.roots(weighting_tf(name)[1]).real)))


def comfort_checks(settle_time: float = 10.0) -> dict[str, Any]:
    """Every check of docs/comfort.md.

    Parameters
    ----------
    settle_time : float
        Settling time whose remaining transient is reported [s] (that of the sine tests).

    Returns
    -------
    dict
        ``results``: ``table3`` (:func:`table_agreement` by weighting), ``wd_10hz``
        (:func:`wd_10hz_entry`), ``discretisations`` (``dt_s`` and ``errors``,
        :func:`discretisation_errors` at 1 ms), ``against_dt`` (:func:`errors_against_dt`),
        ``low_frequency`` (worst error of the filter used over 0.01-0.5 Hz at 1 ms, by
        weighting), ``dc_leak`` (:func:`dc_leak` at 1 ms, by weighting) and ``startup``
        (``time_constant_s`` of the slowest pole, the 0.4 Hz high-pass, shared by both
        weightings; ``settle_time_s``; ``remaining``, ``exp(-settle_time / tau)`` [-]).
    """
    tau = max(startup_time_constant(n) for n in WEIGHTINGS)
    settle = require_positive("settle_time", settle_time, "s")
    return {"results": {
        "table3": {n: table_agreement(n) for n in WEIGHTINGS},
        "wd_10hz": wd_10hz_entry(),
        "discretisations": {"dt_s": 1e-3, "band_hz": list(DISCRETISATION_BAND),
                            "errors": discretisation_errors(1e-3)},
        "against_dt": errors_against_dt(),
        "low_frequency": {"dt_s": 1e-3, "band_hz": [0.01, 0.5],
                          **{n: worst_error(n, "impulse_invariance", 1e-3, (0.01, 0.5))["error"]
                             for n in WEIGHTINGS}},
        "dc_leak": {"dt_s": 1e-3, **{n: dc_leak(n) for n in WEIGHTINGS}},
        "startup": {"time_constant_s": tau, "settle_time_s": settle,
                    "remaining": math.exp(-settle / tau)}},
        "machine": {}}
