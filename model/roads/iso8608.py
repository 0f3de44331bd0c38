"""ISO 8608 random road: the displacement PSD of a road class and a road
synthesised as a sum of cosines with that PSD (docs/roads.md, ISO 8608 random
road)."""

from __future__ import annotations

import math
import warnings
from types import MappingProxyType
from typing import Any, Mapping, Sequence

import numpy as np

from model.parameters import N_WHEELS
from model.roads.profile import DEFAULT_WHEELBASE, RoadProfile, check_time_grid
from model.workbench.validation import (format_values, require_choice, require_int,
                                        require_non_negative, require_positive)

__all__ = ["iso8608_road", "iso8608_psd", "iso8608_waves", "ISO8608_GD_N0", "ISO8608_N0", "ISO8608_BAND"]

ISO8608_N0 = 0.1
"""Reference spatial frequency ``n0`` of ISO 8608 [cycle/m]."""

ISO8608_BAND = (0.011, 2.83)
"""Default spatial-frequency band of the synthesised random road [cycle/m]."""

ISO8608_GD_N0: Mapping[str, float] = MappingProxyType(
    {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
)
"""Geometric-mean displacement PSD ``G_d(n0)`` of ISO 8608 classes A..H
[m^3] (16e-6 m^3 for A, times 4 per class; *not* the class upper bounds)."""


def _iso_class(iso_class: Any) -> str:
    if not isinstance(iso_class, str) or iso_class.upper() not in ISO8608_GD_N0:
        raise ValueError(f"ISO 8608 class must be one of the letters A..H (case-insensitive), "
                         f"got {iso_class!r}")
    return iso_class.upper()


def iso8608_psd(n: Any, iso_class: str = "C", waviness: float = 2.0) -> np.ndarray:
    r"""One-sided ISO 8608 displacement PSD of a road class.

    .. math:: G_d(n) = G_d(n_0) \left(\frac{n}{n_0}\right)^{-w}, \qquad n_0 = 0.1\ \text{cycle/m}

    Parameters
    ----------
    n : array_like
        Spatial frequency [cycle/m], positive.
    iso_class : str
        Class letter A..H (case-insensitive); ``G_d(n0)`` is the class's
        geometric mean, :data:`ISO8608_GD_N0`.
    waviness : float
        Exponent ``w`` [-] (ISO 8608: 2).

    Returns
    -------
    ndarray
        ``G_d(n)`` [m^3], same shape as ``n``.
    """
    gd0 = ISO8608_GD_N0[_iso_class(iso_class)]
    waviness = require_positive("waviness", waviness)
    n = np.asarray(n, dtype=float)
    if np.any(~np.isfinite(n)) or np.any(n <= 0.0):
        raise ValueError("spatial frequency n must be positive and finite [cycle/m]")
    return gd0 * (n / ISO8608_N0) ** (-waviness)


def _waves(iso_class: str, lo: float, hi: float, n_waves: int, spacing: str,
           waviness: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies ``n_k`` [cycle/m] and amplitudes ``a_k`` [m] of checked settings."""
    if spacing == "linear":
        edges = np.linspace(lo, hi, n_waves + 1)
        n_k = 0.5 * (edges[:-1] + edges[1:])
    else:
        edges = np.geomspace(lo, hi, n_waves + 1)
        n_k = np.sqrt(edges[:-1] * edges[1:])
    dn = np.diff(edges)
    return n_k, np.sqrt(2.0 * iso8608_psd(n_k, iso_class, waviness) * dn)


def _check_band(band: Sequence[float]) -> tuple[float, float]:
    try:
        lo, hi = band
    except (TypeError, ValueError):
        raise ValueError(f"band must be a pair (n_min, n_max) in cycle/m, "
                         f"got {format_values(band)}") from None
    lo = require_positive("band lower limit n_min", lo, "cycle/m")
    hi = require_positive("band upper limit n_max", hi, "cycle/m")
    if not lo < hi:
        raise ValueError(f"band must be increasing (n_min < n_max), got ({lo}, {hi}) cycle/m")
    return lo, hi


def iso8608_waves(iso_class: str = "C", band: Sequence[float] = ISO8608_BAND,
                  n_waves: int = 2000, *, spacing: str = "log", waviness: float = 2.0
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The cosines of :func:`iso8608_road`: their spatial frequencies and amplitudes.

    Parameters
    ----------
    iso_class : str
        ISO 8608 class letter A..H (case-insensitive).
    band : (float, float)
        Spatial-frequency band ``(n_min, n_max)`` [cycle/m], positive and increasing.
    n_waves : int
        Number ``K`` of cosines per track.
    spacing : {"log", "linear"}
        Frequency bins, as for :func:`iso8608_road`.
    waviness : float
        PSD exponent ``w`` [-] (ISO 8608: 2).

    Returns
    -------
    n_k, a_k : numpy.ndarray
        Spatial frequency of each cosine [cycle/m] and its amplitude
        ``a_k = sqrt(2 G_d(n_k) dn_k)`` [m]; each carries the variance ``a_k^2 / 2`` [m^2].
    """
    lo, hi = _check_band(band)
    return _waves(_iso_class(iso_class), lo, hi, require_int("n_waves", n_waves, 1),
                  require_choice("spacing", spacing, ("linear", "log"), case_sensitive=False),
                  require_positive("waviness", waviness))


def _cosine_sum(t0: float, dt: float, n: int, omega: np.ndarray, coef: np.ndarray) -> np.ndarray:
    r"""``Re sum_k coef[k, m] exp(i omega_k (t0 + j dt))`` for ``j = 0..n-1``.

    Blocked evaluation: with ``j = b B + i``, ``exp(i w (t0 + j dt)) =
    exp(i w i dt) exp(i w (t0 + b B dt))``, so each block of ``B`` samples is
    one real matrix product ``[cos, -sin] @ [Re c; Im c]``; every phase is
    computed directly (no accumulated rounding), in ``O(n K)`` multiply-adds
    and ``O((B + n/B) K)`` trigonometric evaluations.
    """
    block = int(min(n, max(16, math.ceil(math.sqrt(n)))))
    phase = np.outer(np.arange(block) * dt, omega)                       # (B, K)
    inner = np.hstack([np.cos(phase), -np.sin(phase)])                   # (B, 2K)
    out = np.empty((n, coef.shape[1]))
    for first in range(0, n, block):
        rows = min(block, n - first)
        shifted = coef * np.exp(1j * omega * (t0 + first * dt))[:, None]  # (K, M)
        out[first:first + rows] = inner[:rows] @ np.vstack([shifted.real, shifted.imag])
    return out


def _fade(x: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Raised-cosine ramp ``w(x)`` from 0 at ``x <= 0`` to 1 at ``x >= length``
    and its derivative ``dw/dx`` [1/m]."""
    s = np.clip(x / length, 0.0, 1.0)
    w = 0.5 * (1.0 - np.cos(math.pi * s))
    dw = np.where((x > 0.0) & (x < length), 0.5 * math.pi / length * np.sin(math.pi * s), 0.0)
    return w, dw


def iso8608_road(t: Any, iso_class: str = "C", speed: float = 20.0, seed: int = 0,
                 wheelbase: float | None = DEFAULT_WHEELBASE,
                 band: Sequence[float] = ISO8608_BAND, n_waves: int = 2000, *,
                 spacing: str = "log", waviness: float = 2.0, fade_in: float = 0.0,
                 tracks: str = "independent") -> RoadProfile:
    r"""ISO 8608 random road synthesised as a sum of cosines (docs/roads.md).

    Each track is, as a function of the distance ``x`` [m] travelled by the
    front axle (``x = v t``),

    .. math::

        z(x) = \sum_{k=1}^{K} \sqrt{2\, G_d(n_k)\, \Delta n_k}\,
               \cos(2 \pi n_k x + \varphi_k),
        \qquad G_d(n) = G_d(n_0) \left(\frac{n}{n_0}\right)^{-w},

    with phases ``phi_k`` uniform on ``[0, 2 pi)``. Each cosine carries the
    power ``G_d(n_k) Delta n_k`` of its frequency bin, so the one-sided PSD of
    ``z`` is ``G_d`` over the band. At speed ``v`` the temporal frequency is
    ``f = n v``; the rate is the analytic derivative
    ``z' = -v sum_k a_k 2 pi n_k sin(2 pi n_k x + phi_k)``.

    Parameters
    ----------
    t : array_like, shape (N,)
        Uniform time grid [s].
    iso_class : str
        ISO 8608 class letter A..H (case-insensitive); ``G_d(n0)`` is the
        class's geometric mean (16e-6 m^3 for A, x4 per class).
    speed : float
        Forward speed ``v`` [m/s], positive.
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives identical
        arrays.
    wheelbase : float or None
        Wheelbase [m]; the rear wheels see the front track of their side at
        ``x - wheelbase``, i.e. delayed by ``wheelbase / speed``. ``None`` or 0
        gives no delay.
    band : (float, float)
        Spatial-frequency band ``(n_min, n_max)`` [cycle/m], positive and
        increasing (default 0.011 to 2.83 cycle/m).
    n_waves : int
        Number ``K`` of cosines per track.
    spacing : {"log", "linear"}
        Frequency bins log-spaced (default: geometric bin edges, ``n_k`` the
        geometric mean of its bin's edges, for which ``G_d(n_k) Delta n_k`` is
        exactly the bin's integral when ``w = 2``; the road is not periodic)
        or evenly spaced (``Delta n = (n_max - n_min)/K``, midpoints; the road
        then repeats every ``1/Delta n`` metres, 709 m with the defaults, and
        its variance sits in the few lowest cosines, 11 % in the first one).
    waviness : float
        PSD exponent ``w`` [-] (ISO 8608: 2).
    fade_in : float
        Length of a raised-cosine ramp [s of travel, i.e. ``fade_in * v`` metres]
        that brings the road in from zero height at ``x = 0``, so that a vehicle
        starting at rest on a flat road sees no jump; the rate includes the
        ramp's derivative. 0 (default) disables it: the road is then defined
        for all ``x``, also behind the start.
    tracks : {"independent", "identical"}
        Left and right tracks with independent phases (default; drawn from
        the same generator, left first) or the left track on both sides.

    Returns
    -------
    RoadProfile
        Named ``"random"``.

    Warns
    -----
    RuntimeWarning
        If ``n_max v`` exceeds the Nyquist frequency ``1/(2 dt)`` of the grid
        (the sampled road is then aliased).

    Notes
    -----
    The variance of each track is ``sum_k G_d(n_k) Delta n_k``, close to
    ``G_d(n0) n0^2 (1/n_min - 1/n_max)`` for ``w = 2`` (class C: 15 mm RMS).
    """
    tt, dt = check_time_grid(t)
    iso_class = _iso_class(iso_class)
    speed = require_positive("speed", speed, "m/s")
    seed = require_int("seed", seed, 0)
    wb = None if wheelbase is None else require_non_negative("wheelbase", wheelbase, "m")
    lo, hi = _check_band(band)
    n_waves = require_int("n_waves", n_waves, 1)
    spacing = require_choice("spacing", spacing, ("linear", "log"), case_sensitive=False)
    waviness = require_positive("waviness", waviness)
    fade_in = require_non_negative("fade_in", fade_in, "s")
    tracks = require_choice("tracks", tracks, ("independent", "identical"), case_sensitive=False)
    nyquist = 0.5 / dt
    if hi * speed > nyquist:
        warnings.warn(f"road band reaches {hi * speed:.4g} Hz at {speed} m/s (n_max = {hi} "
                      f"cycle/m), above the grid's Nyquist frequency {nyquist:.4g} Hz "
                      f"(dt = {dt:.4g} s): the sampled road is aliased", RuntimeWarning,
                      stacklevel=2)

    n_k, amp = _waves(iso_class, lo, hi, n_waves, spacing, waviness)

    rng = np.random.default_rng(seed)
    phases = rng.uniform(0.0, 2.0 * math.pi, size=(2, n_waves))
    if tracks == "identical":
        phases[1] = phases[0]

    omega = 2.0 * math.pi * n_k * speed                                     # [rad/s]
    delay = 0.0 if wb is None else wb / speed
    c_left = amp * np.exp(1j * phases[0])
    c_right = amp * np.exp(1j * phases[1])
    rear = np.exp(-1j * omega * delay)
    # columns: height, rate of FL, FR, RL, RR
    coef = np.column_stack([c_left, 1j * omega * c_left, c_right, 1j * omega * c_right,
                            c_left * rear, 1j * omega * c_left * rear,
                            c_right * rear, 1j * omega * c_right * rear])
    # Evaluate at the exact grid start; uniform to 1e-6 dt by _check_time.
    out = _cosine_sum(float(tt[0]), dt, tt.size, omega, coef)
    height = out[:, 0::2].copy()
    rate = out[:, 1::2].copy()

    if fade_in > 0.0:
        ramp = fade_in * speed
        for wheel in range(N_WHEELS):
            x = speed * (tt - (delay if wheel >= 2 else 0.0))
            w, dw = _fade(x, ramp)
            rate[:, wheel] = w * rate[:, wheel] + speed * dw * height[:, wheel]
            height[:, wheel] = w * height[:, wheel]

    settings = {"iso_class": iso_class, "speed": speed, "seed": seed, "wheelbase": wb,
                "band": [lo, hi], "n_waves": n_waves, "spacing": spacing,
                "waviness": waviness, "fade_in": fade_in, "tracks": tracks}
    return RoadProfile(tt, height, rate, "random", settings)
