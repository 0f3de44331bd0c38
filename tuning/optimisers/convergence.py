"""When a run of :func:`tuning.optimisers.driver.minimize` has converged: its ``success``.

A population optimiser has no gradient to test, so, as pymoo's default termination
(``ftol`` over a sliding window of ``period`` generations), a colony has *converged* when
its best cost has stopped falling: over the last ``period`` iterations it fell by at most
``ftol`` relative to its size (the test of scipy's L-BFGS-B, taken over a window instead
of one step),

    (f[n - period] - f[n]) / max(|f[n - period]|, |f[n]|, 1) <= ftol,

with ``f[i]`` the best cost at the end of iteration ``i`` and ``n`` the last one.  When a
``target`` is given, a colony has converged instead when its best cost is at most the
target.  Running out of iterations is no convergence: a run that still improved over its
last ``period`` iterations, or ran fewer, or found no finite cost, has not converged.

By default the test only judges the finished run; ``stop=True`` ends the run at the first
iteration after which every colony has converged.  The paper's ABC runs its MCN cycles
(Table 2), so the tuning job never stops early.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from model.workbench.validation import require_finite, require_int, require_non_negative

__all__ = ["Convergence", "converged", "verdict"]


@dataclass(frozen=True)
class Convergence:
    """The convergence test of :func:`tuning.optimisers.driver.minimize` (module docstring).

    Parameters
    ----------
    ftol : float
        Largest fall of the best cost over the last ``period`` iterations, relative to
        ``max(|f|, 1)``, that counts as converged (>= 0; default 1e-8).
    period : int
        Iterations (ABC: cycles) over which the fall is taken (>= 1; default 20).
    target : float or None
        If given, a colony has converged when its best cost is at most this (in the
        objective's units), and ``ftol`` and ``period`` are not used.
    stop : bool
        End the run as soon as every colony has converged (default False: run every
        iteration, as the paper's fixed MCN).
    """

    ftol: float = 1e-8
    period: int = 20
    target: float | None = None
    stop: bool = False

    def __post_init__(self) -> None:
        require_non_negative("ftol", self.ftol)
        require_int("period", self.period, 1)
        if self.target is not None:
            require_finite("target", self.target)
        if not isinstance(self.stop, bool):
            raise ValueError(f"stop must be True or False, got {self.stop!r}")


def converged(history: ArrayLike, test: Convergence) -> NDArray[np.bool_]:
    """Which colonies have converged by ``test``, given their best cost per iteration.

    Parameters
    ----------
    history : array_like, shape (n + 1,) or (n + 1, K)
        Best cost so far at the end of iterations 0..n (+inf while none was finite), in
        the objective's units.
    test : Convergence
        The test.

    Returns
    -------
    ndarray of bool, shape (K,)
        True for each colony that has converged.
    """
    h = np.asarray(history, float).reshape(len(history), -1)
    last = h[-1]
    if test.target is not None:
        return np.isfinite(last) & (last <= test.target)
    if h.shape[0] <= test.period:
        return np.zeros(h.shape[1], bool)
    before = h[-1 - test.period]
    with np.errstate(invalid="ignore"):
        scale = np.maximum(np.maximum(np.abs(before), np.abs(last)), 1.0)
        fall = (before - last) / scale
    return np.isfinite(before) & np.isfinite(last) & (fall <= test.ftol)


def verdict(history: ArrayLike, test: Convergence, unit: str = "cycles") -> str:
    """One sentence saying whether, and by which criterion, the run has converged.

    Parameters
    ----------
    history : array_like, shape (n + 1,) or (n + 1, K)
        As for :func:`converged`.
    test : Convergence
        The test.
    unit : str
        What an iteration is called ("cycles" for the ABC, "iterations" for the others).

    Returns
    -------
    str
        "Converged: ..." or "Not converged: ...", ending with a full stop.
    """
    h = np.asarray(history, float).reshape(len(history), -1)
    ok = converged(h, test)
    K, n = h.shape[1], h.shape[0] - 1
    last = h[-1]
    if test.target is not None:
        if ok.all():
            return (f"Converged: best cost {_best(last)} <= target {test.target:.6g}.")
        return (f"Not converged: best cost {_best(last)} > target {test.target:.6g}"
                f"{_which(ok)}.")
    rule = f"ftol = {test.ftol:.3g} (relative) over the last {test.period} {unit}"
    if ok.all():
        return f"Converged: the best cost fell by at most {rule}."
    if n < test.period:
        return (f"Not converged: {n} {unit if n != 1 else unit[:-1]} run, fewer than the "
                f"{test.period} over which the "
                f"test takes the fall of the best cost (ftol = {test.ftol:.3g}).")
    if not np.all(np.isfinite(last)):
        return f"Not converged: no finite cost{_which(np.isfinite(last))}."
    before = h[-1 - test.period]
    if not np.any(~ok & np.isfinite(before)):
        return (f"Not converged: no finite cost {test.period} {unit} before the last"
                f"{_which(np.isfinite(before))}.")
    with np.errstate(invalid="ignore"):
        fall = (before - last) / np.maximum(np.maximum(np.abs(before), np.abs(last)), 1.0)
    worst = int(np.argmax(np.where(~ok & np.isfinite(before), fall, -np.inf)))
    which = "" if K == 1 else f" (colony {worst + 1} of {K}, the most)"
    return (f"Not converged: the best cost fell by {before[worst] - last[worst]:.3g} "
            f"(relative {fall[worst]:.3g}){which} over the last {test.period} {unit}, more than "
            f"ftol = {test.ftol:.3g}.")


def _best(last: NDArray[np.float64]) -> str:
    return f"{last[0]:.6g}" if last.size == 1 else f"{np.max(last):.6g} (worst colony)"


def _which(ok: NDArray[np.bool_]) -> str:
    if ok.size == 1:
        return ""
    bad = [str(k + 1) for k in np.flatnonzero(~ok)]
    return f" for colon{'y' if len(bad) == 1 else 'ies'} {', '.join(bad)} of {ok.size}"
