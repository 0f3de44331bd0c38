"""ISO 2631-1 frequency weightings and ride-comfort measures.

The weightings ``Wk`` (vertical, z) and ``Wd`` (horizontal, x and y) of
ISO 2631-1:1997 are built from the filter parameters of its Annex A
(normative, "Mathematical definition of the frequency weightings"), listed
in docs/comfort.md; no tabulated response is used anywhere in this
module. Each weighting is the product of

* a band-limiting high-pass (2nd-order Butterworth, ``f1`` = 0.4 Hz),
* a band-limiting low-pass (2nd-order Butterworth, ``f2`` = 100 Hz),
* an acceleration-velocity transition (``f3``, ``f4``, ``Q4``),
* an upward step (``f5``, ``Q5``, ``f6``, ``Q6``; ``Wk`` only).

Time series are weighted by an impulse-invariant discretisation of the
analog weighting with a DC correction (see :func:`weight_signal`); its
measured magnitude error against the analog weighting is below 0.03 % over
0.5-80 Hz at ``dt`` = 1 ms (docs/comfort.md).

Measures: weighted r.m.s. acceleration (clause 6.1), vibration dose value
(clause 6.3.2), vibration total value (clause 6.5) and the comfort reactions
of Annex C (informative, clause C.2.3).
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from model.workbench.validation import require_non_negative, require_positive

__all__ = [
    "WEIGHTINGS",
    "WeightingParameters",
    "weighting_parameters",
    "weighting_tf",
    "weighting_sections",
    "weighting_response",
    "discrete_weighting_response",
    "weight_signal",
    "weighted_rms",
    "vdv",
    "total_value",
    "comfort_label",
]

_TWO_PI = 2.0 * math.pi
_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)

#: Step [s] above which :func:`weight_signal` warns: with a Nyquist frequency
#: below 2 f2 = 200 Hz the discrete weighting errs by more than about 1 %
#: somewhere in 0.5-80 Hz (docs/comfort.md, table of errors against dt).
_DT_WARN = 2.5e-3


@dataclass(frozen=True)
class WeightingParameters:
    """Filter parameters of one ISO 2631-1 weighting (Annex A).

    Attributes
    ----------
    f1 : float
        Corner of the band-limiting high-pass [Hz].
    f2 : float
        Corner of the band-limiting low-pass [Hz].
    f3 : float
        Zero of the acceleration-velocity transition [Hz].
    f4 : float
        Pole pair of the acceleration-velocity transition [Hz].
    q4 : float
        Quality factor of the ``f4`` pole pair [-].
    f5 : float or None
        Zero pair of the upward step [Hz]; ``None`` when the weighting has no
        step filter (``f5 = f6 = inf`` in the standard).
    q5 : float or None
        Quality factor of the ``f5`` zero pair [-].
    f6 : float or None
        Pole pair of the upward step [Hz].
    q6 : float or None
        Quality factor of the ``f6`` pole pair [-].
    q1 : float
        Quality factor of both band-limiting filters [-], 1/sqrt(2).
    """

    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None
    q1: float = _Q_BUTTERWORTH

    @property
    def has_step(self) -> bool:
        """Whether the weighting includes the upward-step filter."""
        return self.f5 is not None


# ISO 2631-1:1997 Annex A parameters (docs/comfort.md); gain K = 1.
WEIGHTINGS: dict[str, WeightingParameters] = {
    "Wk": WeightingParameters(
        f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91
    ),
    "Wd": WeightingParameters(f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63),
}
"""Parameters of the supported weightings, keyed by name."""


def weighting_parameters(name: str) -> WeightingParameters:
    """Return the Annex A filter parameters of a weighting.

    Parameters
    ----------
    name : str
        Weighting name, ``"Wk"`` (vertical) or ``"Wd"`` (horizontal).

    Returns
    -------
    WeightingParameters
        Corner frequencies [Hz] and quality factors [-].

    Raises
    ------
    ValueError
        If ``name`` is not a supported weighting.
    """
    try:
        return WEIGHTINGS[name]
    except (KeyError, TypeError):
        valid = ", ".join(repr(k) for k in WEIGHTINGS)
        raise ValueError(f"unknown weighting {name!r}; expected one of {valid}") from None


def _analog_sections(name: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """Second-order factors ``(num, den)`` in ``s`` [rad/s], descending powers."""
    p = weighting_parameters(name)
    w1, w2, w3, w4 = (_TWO_PI * f for f in (p.f1, p.f2, p.f3, p.f4))
    sections = [
        # high-pass  s^2 / (s^2 + s w1/Q1 + w1^2)
        (np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / p.q1, w1**2])),
        # low-pass   w2^2 / (s^2 + s w2/Q1 + w2^2)
        (np.array([0.0, 0.0, w2**2]), np.array([1.0, w2 / p.q1, w2**2])),
        # a-v transition (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
        (np.array([0.0, w4**2 / w3, w4**2]), np.array([1.0, w4 / p.q4, w4**2])),
    ]
    if p.has_step:
        w5, w6 = _TWO_PI * p.f5, _TWO_PI * p.f6
        # upward step (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) * (w5/w6)^2
        sections.append(
            (np.array([1.0, w5 / p.q5, w5**2]), np.array([1.0, w6 / p.q6, w6**2]))
        )
    return sections


def weighting_sections(name: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """The second-order factors of a weighting, each as polynomials in ``s``.

    Parameters
    ----------
    name : str
        Weighting name, ``"Wk"`` or ``"Wd"``.

    Returns
    -------
    list of (numpy.ndarray, numpy.ndarray)
        ``(num, den)`` of the band-limiting high-pass (corner ``f1``), the low-pass
        (``f2``), the a-v transition (poles at ``f4``) and, for ``Wk``, the upward step
        (poles at ``f6``), in descending powers of ``s`` [rad/s]; their product is
        :func:`weighting_tf`.
    """
    return [(b.copy(), a.copy()) for b, a in _analog_sections(name)]


def weighting_tf(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Analog transfer function of a weighting as polynomials in ``s``.

    Parameters
    ----------
    name : str
        Weighting name, ``"Wk"`` or ``"Wd"``.

    Returns
    -------
    num, den : numpy.ndarray
        Numerator and denominator coefficients in descending powers of the
        Laplace variable ``s`` [rad/s] (``scipy.signal`` convention), so that
        ``W(f) = polyval(num, 2j pi f) / polyval(den, 2j pi f)``. ``Wk`` is of
        order 8, ``Wd`` of order 6; both have gain 1 (``K`` = 1).

    Notes
    -----
    ISO 2631-1:1997, Annex A. With :math:`\\omega_i = 2 \\pi f_i` and
    :math:`Q_1 = 1/\\sqrt{2}`:

    .. math::

        H_h = \\frac{s^2}{s^2 + \\omega_1 s / Q_1 + \\omega_1^2}, \\quad
        H_l = \\frac{\\omega_2^2}{s^2 + \\omega_2 s / Q_1 + \\omega_2^2},

        H_t = \\frac{1 + s/\\omega_3}{1 + s/(Q_4 \\omega_4) + s^2/\\omega_4^2},
        \\quad
        H_s = \\frac{1 + s/(Q_5 \\omega_5) + s^2/\\omega_5^2}
                    {1 + s/(Q_6 \\omega_6) + s^2/\\omega_6^2}
              \\frac{\\omega_5^2}{\\omega_6^2},

        W = H_h H_l H_t H_s \\quad (H_s = 1 \\text{ for } W_d).

    For responses prefer :func:`weighting_response`, which evaluates the
    factors separately and is better conditioned than these expanded
    polynomials.

    Examples
    --------
    >>> num, den = weighting_tf("Wd")
    >>> len(den) - 1
    6
    """
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in _analog_sections(name):
        num, den = np.polymul(num, b), np.polymul(den, a)
    return np.trim_zeros(num, "f"), den


def _as_frequencies(f: ArrayLike) -> np.ndarray:
    freq = np.asarray(f, dtype=float)
    if not np.all(np.isfinite(freq)) or np.any(freq < 0):
        bad = freq.ravel()[~(np.isfinite(freq.ravel()) & (freq.ravel() >= 0))][0]
        raise ValueError(f"frequencies must be finite and non-negative, got {bad} Hz")
    return freq


def weighting_response(name: str, f: ArrayLike) -> np.ndarray:
    """Complex frequency response of the analog weighting.

    Parameters
    ----------
    name : str
        Weighting name, ``"Wk"`` or ``"Wd"``.
    f : array_like
        Frequencies [Hz], finite and non-negative.

    Returns
    -------
    numpy.ndarray
        ``W(j 2 pi f)`` [-], complex, of the shape of ``f``. Its modulus is the
        weighting factor of ISO 2631-1 Table 3 (which prints it rounded).

    Examples
    --------
    >>> round(float(abs(weighting_response("Wk", 1.0))), 3)
    0.482
    """
    freq = _as_frequencies(f)
    s = 1j * _TWO_PI * freq
    h = np.ones_like(s)
    for b, a in _analog_sections(name):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


def _check_dt(dt: float) -> float:
    return require_positive("time step dt", dt, "s")


@functools.lru_cache(maxsize=64)
def _discrete_sections(name: str, dt: float) -> tuple[tuple[tuple[np.ndarray, np.ndarray], ...],
                                                     float]:
    """Parallel real sections ``(b, a)`` in ``z^-1`` and feedthrough ``d``.

    Computed once per weighting and step (cached; the arrays are read-only).

    Impulse invariance term by term of the partial-fraction expansion
    ``W(s) = sum r_i / (s - p_i)`` (distinct poles, relative degree >= 2 so
    that the impulse response starts at zero): ``r_i / (s - p_i)`` becomes
    ``dt r_i / (1 - exp(p_i dt) z^-1)``. The feedthrough ``d`` then restores
    the analog DC gain ``W(0) = 0`` exactly.
    """
    sections = _analog_sections(name)
    poles = np.concatenate([np.roots(a) for _, a in sections])
    lead = np.prod([a[0] for _, a in sections])
    residues = np.empty_like(poles)
    for i, p in enumerate(poles):
        numerator = np.prod([np.polyval(b, p) for b, _ in sections])
        others = np.delete(poles, i)
        residues[i] = numerator / (lead * np.prod(p - others))
    z_poles = np.exp(poles * dt)

    out: list[tuple[np.ndarray, np.ndarray]] = []
    dc = 0.0
    for p, r, e in zip(poles, residues, z_poles):
        if p.imag < 0:
            continue  # the conjugate partner carries the pair
        if p.imag == 0:
            b = np.array([dt * r.real, 0.0])
            a = np.array([1.0, -e.real])
        else:
            # dt r/(1 - e z^-1) + conj  ->  real biquad
            b = np.array([2 * dt * r.real, -2 * dt * (r * np.conj(e)).real, 0.0])
            a = np.array([1.0, -2 * e.real, abs(e) ** 2])
        b.setflags(write=False)
        a.setflags(write=False)
        out.append((b, a))
        dc += np.sum(b) / np.sum(a)
    # W(0) = 0 (high-pass double zero at s = 0): cancel the small aliasing leak.
    return tuple(out), -dc


def discrete_weighting_response(name: str, f: ArrayLike, dt: float) -> np.ndarray:
    """Frequency response of the discrete weighting used by :func:`weight_signal`.

    Parameters
    ----------
    name : str
        Weighting name, ``"Wk"`` or ``"Wd"``.
    f : array_like
        Frequencies [Hz], finite and non-negative (meaningful below the
        Nyquist frequency ``1/(2 dt)``).
    dt : float
        Sampling step [s], positive.

    Returns
    -------
    numpy.ndarray
        ``H(exp(j 2 pi f dt))`` [-], complex, of the shape of ``f``. Compare
        with :func:`weighting_response` to measure the discretisation error.
    """
    freq = _as_frequencies(f)
    step = _check_dt(dt)
    zinv = np.exp(-1j * _TWO_PI * freq * step)
    sections, d = _discrete_sections(name, step)
    h = np.full(freq.shape, d, dtype=complex)
    for b, a in sections:
        h = h + np.polyval(b[::-1], zinv) / np.polyval(a[::-1], zinv)
    return h


def _check_signal(acc: ArrayLike, dt: float, min_samples: int = 2) -> np.ndarray:
    x = np.asarray(acc, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"acceleration must be a 1-D array, got shape {x.shape}")
    if x.size < min_samples:
        raise ValueError(
            f"acceleration signal too short: need at least {min_samples} samples, got {x.size}"
        )
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"acceleration has a non-finite value ({x[i]}) at index {i} (t = {i * dt:g} s)"
            f"; {bad.size} bad sample(s) in total"
        )
    return x


def weight_signal(acc: ArrayLike, dt: float, name: str = "Wk") -> np.ndarray:
    """Frequency-weight a uniformly sampled acceleration time series.

    Parameters
    ----------
    acc : array_like
        Acceleration [m/s^2], 1-D, uniformly sampled, at least 2 samples, all
        finite. The filter starts at rest (zero initial state).
    dt : float
        Sampling step [s], positive.
    name : str, optional
        Weighting name, ``"Wk"`` (vertical, default) or ``"Wd"`` (horizontal).

    Returns
    -------
    numpy.ndarray
        Weighted acceleration ``a_w`` [m/s^2], same length as ``acc``.

    Raises
    ------
    ValueError
        Unknown weighting, ``dt <= 0``, signal not 1-D or shorter than 2
        samples, or a NaN/inf sample (the message names its index and time).

    Warns
    -----
    UserWarning
        If ``dt > 2.5 ms``: the weighting reaches ``f2`` = 100 Hz and the
        discrete filter then errs by more than about 1 % in 0.5-80 Hz.

    Notes
    -----
    The analog weighting (see :func:`weighting_tf`) is discretised by
    impulse invariance of its partial-fraction expansion, run as parallel
    real biquads (``scipy.signal.lfilter``), plus a constant feedthrough that
    makes the DC gain exactly zero as in the analog weighting. Impulse
    invariance treats the samples as those of a band-limited signal; its only
    error is aliasing of the weighting above the Nyquist frequency, small
    because ``W`` falls as :math:`f^{-3}` above ``f2``. Measured magnitude
    error against the analog weighting over 0.5-80 Hz: 0.022 % (``Wk``) and
    0.018 % (``Wd``) at ``dt`` = 1 ms, 0.44 % at 2 ms; for comparison the
    bilinear transform pre-warped per section errs by 1.4 % at 80 Hz and a
    zero-order-hold discretisation (``lsim`` without interpolation) by 1.06 %.

    The first seconds of the output contain the start-up transient of the
    0.4 Hz high-pass (time constant about 0.56 s); pass ``settle_time`` to
    :func:`weighted_rms` or :func:`vdv` to leave it out.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 20, 1e-3)
    >>> aw = weight_signal(np.sin(2 * np.pi * 5 * t), 1e-3, "Wk")
    >>> round(float(np.abs(aw[-2000:]).max()), 3)
    1.039
    """
    step = _check_dt(dt)
    sections, d = _discrete_sections(name, step)  # validates name first
    x = _check_signal(acc, step)
    if step > _DT_WARN:
        warnings.warn(
            f"time step dt = {step:g} s is coarse for {name} (f2 = "
            f"{WEIGHTINGS[name].f2:g} Hz): the discrete weighting errs by more than "
            f"about 1 % in 0.5-80 Hz; use dt <= {_DT_WARN:g} s",
            UserWarning,
            stacklevel=2,
        )
    from scipy.signal import lfilter  # imported here: scipy.signal takes seconds to import

    y = d * x
    for b, a in sections:
        y = y + lfilter(b, a, x)
    return y


def _weighted_tail(acc: ArrayLike, dt: float, name: str, settle_time: float) -> np.ndarray:
    step = _check_dt(dt)
    settle_time = require_non_negative("settle_time", settle_time, "s")
    aw = weight_signal(acc, step, name)
    start = int(math.ceil(settle_time / step - 1e-9))
    if aw.size - start < 2:
        raise ValueError(
            f"signal too short for settle_time = {settle_time:g} s: duration "
            f"{aw.size * step:g} s ({aw.size} samples at dt = {step:g} s) leaves "
            f"{max(aw.size - start, 0)} sample(s), need at least 2"
        )
    return aw[start:]


def weighted_rms(
    acc: ArrayLike, dt: float, name: str = "Wk", settle_time: float = 0.0
) -> float:
    """Frequency-weighted r.m.s. acceleration (ISO 2631-1 clause 6.1).

    Parameters
    ----------
    acc : array_like
        Acceleration [m/s^2], 1-D, uniformly sampled, all finite.
    dt : float
        Sampling step [s], positive.
    name : str, optional
        Weighting name, ``"Wk"`` (default) or ``"Wd"``.
    settle_time : float, optional
        Leading duration [s] of the weighted signal left out of the average
        (filter start-up transient); default 0.

    Returns
    -------
    float
        Weighted r.m.s. acceleration ``a_w`` [m/s^2].

    Notes
    -----
    .. math::

        a_w = \\left[ \\frac{1}{T} \\int_0^T a_w^2(t) \\, dt \\right]^{1/2},

    evaluated as the root mean square of the samples after ``settle_time``.
    A sine of amplitude ``A`` at frequency ``f`` gives ``A |W(f)| / sqrt(2)``.
    The standard's basic method suits crest factors up to 9 (clause 6.2.1);
    above that report :func:`vdv` as well.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0, 20, 1e-3)
    >>> round(weighted_rms(np.sin(2 * np.pi * t), 1e-3, "Wk", settle_time=10), 4)
    0.3412
    """
    aw = _weighted_tail(acc, dt, name, settle_time)
    return float(np.sqrt(np.mean(aw**2)))


def vdv(acc: ArrayLike, dt: float, name: str = "Wk", settle_time: float = 0.0) -> float:
    """Vibration dose value (ISO 2631-1 clause 6.3.2, fourth-power method).

    Parameters
    ----------
    acc : array_like
        Acceleration [m/s^2], 1-D, uniformly sampled, all finite.
    dt : float
        Sampling step [s], positive.
    name : str, optional
        Weighting name, ``"Wk"`` (default) or ``"Wd"``.
    settle_time : float, optional
        Leading duration [s] of the weighted signal left out of the integral;
        default 0.

    Returns
    -------
    float
        Vibration dose value [m/s^1.75].

    Notes
    -----
    .. math::

        \\mathrm{VDV} = \\left[ \\int_0^T a_w^4(t) \\, dt \\right]^{1/4},

    evaluated as a rectangle sum ``(sum a_w[n]^4 dt)^(1/4)`` over the samples
    after ``settle_time``. Unlike :func:`weighted_rms` it grows with the
    duration (as ``T^(1/4)`` for stationary vibration).
    """
    aw = _weighted_tail(acc, dt, name, settle_time)
    return float((np.sum(aw**4) * float(dt)) ** 0.25)


def total_value(
    a_wx: float, a_wy: float, a_wz: float, k: tuple[float, float, float] = (1.0, 1.0, 1.0)
) -> float:
    """Vibration total value of three weighted r.m.s. values (clause 6.5).

    Parameters
    ----------
    a_wx, a_wy, a_wz : float
        Weighted r.m.s. accelerations along x, y (``Wd``) and z (``Wk``)
        [m/s^2], non-negative.
    k : tuple of float, optional
        Multiplying factors ``(k_x, k_y, k_z)`` [-]; ``(1, 1, 1)`` (default)
        for comfort at the seat surface of a seated person.

    Returns
    -------
    float
        ``a_v = sqrt(k_x^2 a_wx^2 + k_y^2 a_wy^2 + k_z^2 a_wz^2)`` [m/s^2],
        the value :func:`comfort_label` is meant for.
    """
    values = (a_wx, a_wy, a_wz)
    values = tuple(require_non_negative(label, v, "m/s^2")
                   for label, v in zip(("a_wx", "a_wy", "a_wz"), values))
    if len(k) != 3 or not all(math.isfinite(c) and c >= 0 for c in k):
        raise ValueError(f"k must be three finite non-negative factors, got {k!r}")
    return float(math.sqrt(sum((c * v) ** 2 for c, v in zip(k, values))))


# ISO 2631-1:1997 Annex C (informative), clause C.2.3: approximate reactions
# to the (total) weighted r.m.s. acceleration in public transport. The bands
# overlap in the standard; [low, high) in m/s^2.
_COMFORT_BANDS: tuple[tuple[float, float, str], ...] = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
)


def comfort_label(a_w: float) -> str:
    """Comfort reaction to a weighted r.m.s. acceleration (Annex C.2.3).

    Parameters
    ----------
    a_w : float
        Weighted r.m.s. acceleration or vibration total value [m/s^2],
        finite and non-negative.

    Returns
    -------
    str
        The reaction, e.g. ``"not uncomfortable"``. The standard's ranges
        overlap (0.315-0.63, 0.5-1, 0.8-1.6, 1.25-2.5, > 2 m/s^2); in an
        overlap both reactions are returned joined by ``" / "``, e.g.
        ``"a little uncomfortable / fairly uncomfortable"`` at 0.55 m/s^2.
        Bands are closed below and open above.

    Examples
    --------
    >>> comfort_label(0.2)
    'not uncomfortable'
    >>> comfort_label(0.9)
    'fairly uncomfortable / uncomfortable'
    """
    a_w = require_non_negative("a_w", a_w, "m/s^2")
    return " / ".join(label for lo, hi, label in _COMFORT_BANDS if lo <= a_w < hi)
