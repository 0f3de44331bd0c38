"""What every optimiser of :func:`tuning.optimisers.driver.minimize` minimises: K lock-step
colonies of a box-bounded objective, evaluated in stacks of candidates and counted.

:func:`check_bounds` reads and checks the bounds (``(D, 2)`` pairs shared by every colony,
``(K, D, 2)``, or a ``scipy.optimize.Bounds``); :class:`Problem` calls the objective in the
form its ``vectorized`` flag names, checks the shapes it returns, takes a non-finite cost
as +inf and counts the evaluations and the calls. It plays the part of pymoo's
``Problem``: the optimisers (:class:`tuning.optimisers.colony.ABCSolver`,
:class:`tuning.optimisers.lockstep.LockstepSolver`) see the objective only through it.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["Problem", "check_bounds"]


def check_bounds(bounds: Any, n_colonies: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lower and upper bounds of K colonies, each of shape (K, D), checked.

    Parameters
    ----------
    bounds : array_like or scipy.optimize.Bounds
        ``(D, 2)`` pairs ``(lower, upper)`` shared by every colony, or ``(K, D, 2)``, in the
        objective's units; finite, lower < upper, and upper - lower finite.
    n_colonies : int
        K, the number of colonies.

    Returns
    -------
    lower, upper : ndarray, shape (K, D)
        New arrays.

    Raises
    ------
    ValueError
        Naming the bad shape, or the dimension (and colony) of a bad pair.
    """
    if hasattr(bounds, "lb") and hasattr(bounds, "ub"):  # scipy.optimize.Bounds
        b = np.stack(np.broadcast_arrays(np.asarray(bounds.lb, float), np.asarray(bounds.ub, float)), -1)
    else:
        try:
            b = np.asarray(bounds, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"bounds must be an array of (lower, upper) pairs: {exc}") from None
    if b.ndim == 2 and b.shape[1] == 2 and b.shape[0] >= 1:
        b = np.broadcast_to(b, (n_colonies, *b.shape))
    elif not (b.ndim == 3 and b.shape[0] == n_colonies and b.shape[2] == 2 and b.shape[1] >= 1):
        raise ValueError(
            f"bounds must have shape (D, 2) or (n_colonies, D, 2) = ({n_colonies}, D, 2), "
            f"got {b.shape}"
        )
    lo, hi = b[..., 0], b[..., 1]
    bad = ~(np.isfinite(lo) & np.isfinite(hi))
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"bounds must be finite, got ({lo[idx]}, {hi[idx]}) for "
            f"{_where(idx, n_colonies)}"
        )
    bad = lo >= hi
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"bounds need lower < upper, got lower = {lo[idx]} >= upper = {hi[idx]} for "
            f"{_where(idx, n_colonies)}"
        )
    with np.errstate(over="ignore"):
        bad = ~np.isfinite(hi - lo)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"bounds too wide: upper - lower = {hi[idx]} - ({lo[idx]}) overflows for "
            f"{_where(idx, n_colonies)}"
        )
    return np.array(lo, dtype=float), np.array(hi, dtype=float)


def _where(idx: tuple[int, ...], n_colonies: int) -> str:
    k, j = idx
    return f"dimension {j}" if n_colonies == 1 else f"colony {k}, dimension {j}"


class Problem:
    """K lock-step colonies of a box-bounded objective, evaluated in stacks and counted.

    Parameters
    ----------
    fun : callable
        The objective, in the form of ``vectorized`` and K (see
        :func:`tuning.optimisers.driver.minimize`): ``f(x) -> float`` or ``f(X) -> (K,)``
        for one candidate set, ``f(X) -> (S,)`` or ``(S, K)`` for a stack of S.
    lower, upper : ndarray, shape (K, D)
        Checked bounds (:func:`check_bounds`), in the objective's units.
    args : tuple
        Extra arguments passed to ``fun``.
    vectorized : bool
        Whether ``fun`` takes a stack of candidate sets.

    Attributes
    ----------
    nfev : int
        Candidate sets evaluated (one candidate per colony), however they were batched.
    n_calls : int
        Python calls of ``fun``.
    """

    def __init__(self, fun: Callable[..., Any], lower: NDArray[np.float64],
                 upper: NDArray[np.float64], *, args: tuple[Any, ...] = (),
                 vectorized: bool = False) -> None:
        if not callable(fun):
            raise ValueError(f"fun must be callable, got {type(fun).__name__}")
        self.fun, self.args, self.vectorized = fun, tuple(args), bool(vectorized)
        self.lower, self.upper = lower, upper
        self.n_colonies, self.dim = lower.shape
        self.nfev = self.n_calls = 0

    def evaluate(self, V: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Costs of a stack of candidate sets; non-finite costs become +inf.

        Parameters
        ----------
        V : ndarray, shape (S, K, D)
            S candidate sets, one candidate per colony (``fun`` receives copies).

        Returns
        -------
        cost : ndarray, shape (S, K)
            The costs, +inf where ``fun`` returned NaN or +-inf.
        bad : ndarray of bool, shape (S, K)
            Where the cost was not finite.

        Raises
        ------
        ValueError
            If ``fun`` returns the wrong shape.
        """
        S, K = V.shape[0], self.n_colonies
        if self.vectorized:
            arg = V.copy() if K > 1 else V[:, 0, :].copy()
            out = np.asarray(self.fun(arg, *self.args), dtype=float)
            want = (S, K) if K > 1 else (S,)
            if out.shape != want and not (K == 1 and out.shape == (S, 1)):
                raise ValueError(
                    f"vectorised objective must return shape {want} for input of shape "
                    f"{arg.shape}, got {out.shape}"
                )
            out = out.reshape(S, K)
            self.n_calls += 1
        else:
            out = np.empty((S, K))
            for s in range(S):
                arg = V[s].copy() if K > 1 else V[s, 0].copy()
                val = np.asarray(self.fun(arg, *self.args), dtype=float)
                if K > 1 and val.shape != (K,):
                    raise ValueError(
                        f"objective must return {K} costs (shape ({K},)) for input of shape "
                        f"{arg.shape}, got shape {val.shape}"
                    )
                if K == 1 and val.size != 1:
                    raise ValueError(
                        f"objective must return a scalar for input of shape {arg.shape}, "
                        f"got shape {val.shape}"
                    )
                out[s] = val.reshape(K)
            self.n_calls += S
        self.nfev += S
        bad = ~np.isfinite(out)
        out[bad] = math.inf
        return out, bad
