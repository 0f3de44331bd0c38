"""Standard test functions for the ABC optimiser (Karaboga and Basturk 2007).

Every function takes points along the last axis, ``x[..., D]``, and returns
the cost of each point, shape ``x.shape[:-1]`` (a float for a single point), so
that the same function serves as a plain objective ``f(x) -> float`` and as a
vectorised one ``f(X) -> (S,)``.  All have their global minimum 0; the
minimiser is the origin except for Rosenbrock (all ones).

References
----------
.. [1] D. Karaboga and B. Basturk, "A powerful and efficient algorithm for
   numerical function optimization: artificial bee colony (ABC) algorithm",
   J. Global Optim. 39 (2007) 459-471, doi:10.1007/s10898-007-9149-x.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["sphere", "shifted_sphere", "rosenbrock", "rastrigin", "griewank", "ackley"]


def _points(x: ArrayLike) -> NDArray[np.float64]:
    x = np.asarray(x, dtype=float)
    if x.ndim == 0:
        raise ValueError("x must have at least one dimension (points along the last axis)")
    return x


def _out(value: NDArray[np.float64]) -> NDArray[np.float64] | float:
    return float(value) if np.ndim(value) == 0 else value


def sphere(x: ArrayLike) -> NDArray[np.float64] | float:
    r"""Sphere :math:`f(x) = \sum_j x_j^2`; minimum 0 at the origin.

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points, one per row of the last axis.

    Returns
    -------
    ndarray or float
        The value at each point (a float for one point).
    """
    x = _points(x)
    return _out(np.sum(x * x, axis=-1))


def shifted_sphere(x: ArrayLike, centre: ArrayLike) -> NDArray[np.float64] | float:
    r"""Sphere shifted to ``centre``: :math:`f(x) = \sum_j (x_j - c_j)^2`.

    ``centre`` broadcasts against ``x``; with ``x`` of shape ``(K, D)`` and
    ``centre`` of shape ``(K, D)`` row k is scored against its own centre.

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points, one per row of the last axis.
    centre : array_like
        The minimum, broadcast against ``x``.

    Returns
    -------
    ndarray or float
        The value at each point (a float for one point).
    """
    d = _points(x) - np.asarray(centre, dtype=float)
    return _out(np.sum(d * d, axis=-1))


def rosenbrock(x: ArrayLike) -> NDArray[np.float64] | float:
    r"""Rosenbrock :math:`\sum_{j<D} 100 (x_{j+1} - x_j^2)^2 + (x_j - 1)^2`; minimum 0 at ones.

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points, one per row of the last axis.

    Returns
    -------
    ndarray or float
        The value at each point (a float for one point).
    """
    x = _points(x)
    a = x[..., 1:] - x[..., :-1] ** 2
    b = x[..., :-1] - 1.0
    return _out(np.sum(100.0 * a * a + b * b, axis=-1))


def rastrigin(x: ArrayLike) -> NDArray[np.float64] | float:
    r"""Rastrigin :math:`\sum_j x_j^2 - 10 \cos(2 \pi x_j) + 10`; minimum 0 at the origin.

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points, one per row of the last axis.

    Returns
    -------
    ndarray or float
        The value at each point (a float for one point).
    """
    x = _points(x)
    return _out(np.sum(x * x - 10.0 * np.cos(2.0 * np.pi * x) + 10.0, axis=-1))


def griewank(x: ArrayLike) -> NDArray[np.float64] | float:
    r"""Griewank :math:`1 + \sum_j x_j^2/4000 - \prod_j \cos(x_j/\sqrt{j})`; minimum 0 at the origin.

    The standard form, with the cosine's argument in radians (the reference C
    code divides it by 180/pi, which makes the function nearly a sphere).

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points, one per row of the last axis.

    Returns
    -------
    ndarray or float
        The value at each point (a float for one point).
    """
    x = _points(x)
    j = np.sqrt(np.arange(1, x.shape[-1] + 1, dtype=float))
    return _out(1.0 + np.sum(x * x, axis=-1) / 4000.0 - np.prod(np.cos(x / j), axis=-1))


def ackley(x: ArrayLike) -> NDArray[np.float64] | float:
    r"""Ackley :math:`20 + e - 20 e^{-0.2 \sqrt{\overline{x^2}}} - e^{\overline{\cos 2\pi x}}`; minimum 0 at the origin.

    Parameters
    ----------
    x : array_like, shape (..., D)
        Points, one per row of the last axis.

    Returns
    -------
    ndarray or float
        The value at each point (a float for one point).
    """
    x = _points(x)
    r = np.sqrt(np.mean(x * x, axis=-1))
    c = np.mean(np.cos(2.0 * np.pi * x), axis=-1)
    return _out(20.0 + np.e - 20.0 * np.exp(-0.2 * r) - np.exp(c))
