"""Checks of the roads against their definitions (docs/roads.md): the ISO 8608 road's
realised PSD, the independence of its tracks, the variance of its cosines, its RMS per
class and its generation time, and why the square wave's switch index needs a tolerance.

:func:`road_checks` gathers them as plain JSON (``python -m model.verification roads``);
``tests/model/roads/test_profiles.py`` asserts bounds on the same functions.
"""

from __future__ import annotations

import math
import time
from typing import Any, Sequence

import numpy as np

from model.roads.iso8608 import (ISO8608_BAND, ISO8608_GD_N0, iso8608_psd, iso8608_road,
                                 iso8608_waves)
from model.roads.profile import RoadProfile, time_grid
from model.workbench.validation import require_int, require_positive

__all__ = ["PSD_SPEED", "PSD_STEP", "PSD_LENGTH", "PSD_CASES", "PSD_BAND", "WELCH_SEGMENT",
           "psd_ratios", "psd_check", "height_correlations", "lowest_cosine_share",
           "class_rms", "naive_switch_misses", "generation_time", "road_checks"]

PSD_SPEED = 20.0
"""Speed of the PSD check [m/s]."""

PSD_STEP = 0.1
"""Spatial sample of the PSD check [m] (Nyquist 5 cycle/m, above the band's 2.83)."""

PSD_LENGTH = 2000.0
"""Road length of the PSD check [m]."""

PSD_CASES: tuple[tuple[str, str], ...] = (("B", "linear"), ("E", "log"))
"""(class, bin spacing) of the two roads of the PSD check."""

PSD_BAND = (0.05, 1.6)
"""Spatial-frequency band over which the realised PSD is compared [cycle/m]: five octaves."""

WELCH_SEGMENT = 1000
"""Welch segment of the PSD check [samples]: 0.005 cycle/m bins at 0.1 m."""


def psd_ratios(road: RoadProfile, speed: float = PSD_SPEED,
               band: Sequence[float] = PSD_BAND, nperseg: int = WELCH_SEGMENT
               ) -> list[dict[str, Any]]:
    """Welch PSD of each wheel's height over the class level ``G_d(n)``.

    The time signal's PSD is converted to spatial frequency (``n = f / v``,
    ``G_d = v G_t``) and divided by :func:`model.roads.iso8608.iso8608_psd` of the
    road's class.

    Parameters
    ----------
    road : RoadProfile
        An ISO 8608 road (``settings["iso_class"]``).
    speed : float
        Its speed ``v`` [m/s].
    band : (float, float)
        Band ``[n_lo, n_hi)`` compared [cycle/m]; its octaves from ``n_lo`` are
        averaged one by one.
    nperseg : int
        Welch segment [samples].

    Returns
    -------
    list of dict
        Per wheel: ``mean`` (mean ratio over the band [-]), ``octaves`` (mean ratio of
        each octave ``[n_lo 2^i, n_lo 2^(i+1))`` [-]), ``min`` and ``max`` (of single
        Welch bins [-]) and ``outside`` (mean ratio above 3.5 cycle/m [-]).
    """
    from scipy.signal import welch

    speed = require_positive("speed", speed, "m/s")
    lo, hi = (require_positive("band limit", b, "cycle/m") for b in band)
    octaves = int(round(math.log2(hi / lo)))
    out = []
    for wheel in range(road.height.shape[1]):
        f, p_t = welch(road.height[:, wheel], fs=1.0 / road.dt, nperseg=nperseg)
        n, g = f[1:] / speed, p_t[1:] * speed
        ratio = g / iso8608_psd(n, road.settings["iso_class"])
        inside = ratio[(n >= lo) & (n < hi)]
        out.append({"mean": float(inside.mean()),
                    "octaves": [float(ratio[(n >= lo * 2.0**i) & (n < lo * 2.0**(i + 1))].mean())
                                for i in range(octaves)],
                    "min": float(inside.min()), "max": float(inside.max()),
                    "outside": float(ratio[n > 3.5].mean())})
    return out


def _psd_road(iso_class: str, spacing: str, n_waves: int, seed: int) -> RoadProfile:
    t = time_grid(PSD_LENGTH / PSD_SPEED, PSD_STEP / PSD_SPEED)
    return iso8608_road(t, iso_class, speed=PSD_SPEED, seed=seed, n_waves=n_waves,
                        spacing=spacing)


def psd_check(iso_class: str = "B", spacing: str = "linear", n_waves: int = 1000,
              seed: int = 1) -> dict[str, Any]:
    """The PSD check of one road: 2 km at 20 m/s sampled every 0.1 m.

    Parameters
    ----------
    iso_class : str
        ISO 8608 class letter.
    spacing : {"log", "linear"}
        Frequency bins.
    n_waves : int
        Cosines per track.
    seed : int
        Seed of the phases.

    Returns
    -------
    dict
        ``iso_class``, ``spacing``, ``wheels`` (:func:`psd_ratios`), ``rate_correlation``
        and ``height_correlation`` (sample correlation of the front-left and front-right
        rates and heights [-]) and ``variance_ratio`` (sample variance of the front-left
        height over ``G_d(n0) n0^2 (1/n_min - 1/n_max)`` [-]).
    """
    road = _psd_road(iso_class, spacing, n_waves, seed)
    lo, hi = ISO8608_BAND
    expected = ISO8608_GD_N0[road.settings["iso_class"]] * 0.1**2 * (1.0 / lo - 1.0 / hi)
    return {"iso_class": road.settings["iso_class"], "spacing": road.settings["spacing"],
            "n_waves": n_waves, "seed": seed, "wheels": psd_ratios(road),
            "rate_correlation": float(np.corrcoef(road.rate[:, 0], road.rate[:, 1])[0, 1]),
            "height_correlation": float(np.corrcoef(road.height[:, 0], road.height[:, 1])[0, 1]),
            "variance_ratio": float(road.height[:, 0].var() / expected)}


def height_correlations(seeds: int = 20, length: float = 1000.0, n_waves: int = 300,
                        spacing: str = "log", iso_class: str = "C") -> list[float]:
    """Left/right sample correlation of the front heights, one per seed.

    Parameters
    ----------
    seeds : int
        Seeds ``0 .. seeds - 1``.
    length : float
        Road length [m], at 20 m/s sampled every 0.1 m.
    n_waves : int
        Cosines per track.
    spacing : {"log", "linear"}
        Frequency bins.
    iso_class : str
        ISO 8608 class letter.

    Returns
    -------
    list of float
        The correlations [-], in seed order.
    """
    seeds = require_int("seeds", seeds, 1)
    t = time_grid(require_positive("length", length, "m") / PSD_SPEED, PSD_STEP / PSD_SPEED)
    return [float(np.corrcoef(*iso8608_road(t, iso_class, speed=PSD_SPEED, seed=s,
                                            n_waves=n_waves, spacing=spacing).height[:, :2].T
                              )[0, 1]) for s in range(seeds)]


def lowest_cosine_share(spacing: str = "linear", n_waves: int = 2000) -> float:
    """Share of a track's variance carried by its lowest cosine.

    Parameters
    ----------
    spacing : {"log", "linear"}
        Frequency bins.
    n_waves : int
        Cosines per track.

    Returns
    -------
    float
        ``a_1^2 / sum_k a_k^2`` [-] (the same for every class).
    """
    _, amp = iso8608_waves("C", n_waves=n_waves, spacing=spacing)
    return float(amp[0] ** 2 / np.sum(amp**2))


def class_rms(classes: str = "ABCD", n_waves: int = 2000, spacing: str = "log"
              ) -> dict[str, float]:
    """RMS height of a track per class: ``sqrt(sum_k a_k^2 / 2)``.

    Parameters
    ----------
    classes : str
        Class letters.
    n_waves : int
        Cosines per track.
    spacing : {"log", "linear"}
        Frequency bins.

    Returns
    -------
    dict
        RMS [m] by class letter.
    """
    return {c: float(math.sqrt(np.sum(iso8608_waves(c, n_waves=n_waves, spacing=spacing)[1] ** 2)
                               / 2.0)) for c in classes}


def naive_switch_misses(frequency: float = 0.7, periods: int = 10, per_period: int = 3000
                        ) -> int:
    """Grid points at which ``floor(2 f t)`` without a tolerance gives the wrong half period.

    On the grid ``dt = T / per_period`` every switch of the square wave falls on a grid
    point; rounding in ``2 f t`` leaves some of them below the integer
    (:func:`model.roads.profiles.square_road` adds a tolerance).

    Parameters
    ----------
    frequency : float
        Square-wave frequency ``f`` [Hz].
    periods : int
        Periods of the grid.
    per_period : int
        Grid steps per period (even).

    Returns
    -------
    int
        How many grid points the naive index puts on the old value.
    """
    f = require_positive("frequency", frequency, "Hz")
    m = require_int("per_period", per_period, 2)
    t = time_grid(require_int("periods", periods, 1) / f, 1.0 / f / m)
    return int(np.sum(np.floor(2 * f * t).astype(int) != np.arange(t.size) // (m // 2)))


def generation_time(duration: float = 10.0, dt: float = 1e-3, n_waves: int = 2000,
                    repeats: int = 3) -> float:
    """Best wall time of generating an ISO 8608 road (machine-dependent).

    Parameters
    ----------
    duration : float
        Road duration [s].
    dt : float
        Time step [s].
    n_waves : int
        Cosines per track.
    repeats : int
        Generations timed; the fastest counts.

    Returns
    -------
    float
        Wall time [s].
    """
    t = time_grid(duration, dt)
    best = math.inf
    for _ in range(require_int("repeats", repeats, 1)):
        start = time.perf_counter()
        iso8608_road(t, "C", n_waves=n_waves)
        best = min(best, time.perf_counter() - start)
    return best


def road_checks() -> dict[str, Any]:
    """Every check of docs/roads.md.

    Returns
    -------
    dict
        ``results``: ``psd`` (:func:`psd_check` of each of :data:`PSD_CASES`, with the
        settings ``length_m``, ``step_m``, ``speed_m_s``, ``band``, ``nperseg``),
        ``height_correlation_seeds`` (:func:`height_correlations` with the default log
        bins and 300 cosines: ``values``, ``mean``), ``correlation_spread`` (population
        standard deviation of those correlations over 20 seeds with 500 cosines, for
        ``linear`` and ``log`` bins), ``lowest_cosine_share`` (linear bins, 2000
        cosines), ``class_rms_m`` (:func:`class_rms`), ``naive_switch_misses``
        (:func:`naive_switch_misses` at 0.7 Hz, 10 periods, 3000 steps per period);
        ``machine``: ``generation_time_s`` (:func:`generation_time` of 10 s at 1 ms with
        2000 cosines).
    """
    heights = height_correlations()
    spread = {sp: float(np.std(height_correlations(n_waves=500, spacing=sp)))
              for sp in ("linear", "log")}
    results = {
        "psd": {"length_m": PSD_LENGTH, "step_m": PSD_STEP, "speed_m_s": PSD_SPEED,
                "band": list(PSD_BAND), "nperseg": WELCH_SEGMENT,
                "roads": [psd_check(c, sp) for c, sp in PSD_CASES]},
        "height_correlation_seeds": {"seeds": len(heights), "n_waves": 300, "length_m": 1000.0,
                                     "values": heights, "mean": float(np.mean(heights))},
        "correlation_spread": {"seeds": 20, "n_waves": 500, "length_m": 1000.0, **spread},
        "lowest_cosine_share": {"spacing": "linear", "n_waves": 2000,
                                "share": lowest_cosine_share()},
        "class_rms_m": class_rms(),
        "naive_switch_misses": {"frequency_hz": 0.7, "periods": 10, "per_period": 3000,
                                "misses": naive_switch_misses()},
    }
    return {"results": results,
            "machine": {"generation_time_s": generation_time(), "duration_s": 10.0,
                        "dt_s": 1e-3, "n_waves": 2000}}
