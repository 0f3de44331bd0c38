"""The modes of a linear model: natural frequency, damping and dominant coordinate."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

if TYPE_CHECKING:
    import control

__all__ = ["modal_table", "format_modal_table"]


def _coordinate(name: str, names: Sequence[str]) -> str:
    """Group a rate ``d<q>`` (or a measured rate ``v_<x>`` with ``z_<x>``) with its
    coordinate when both are states."""
    if name.startswith("d") and name[1:] in names:
        return name[1:]
    if name.startswith("v_") and "z_" + name[2:] in names:
        return "z_" + name[2:]
    return name


def modal_table(sys_or_A: control.StateSpace | np.ndarray,
                state_names: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Natural frequencies, damping and dominant coordinate of every mode.

    Parameters
    ----------
    sys_or_A : control.StateSpace or ndarray
        A state-space model (its ``state_labels`` name the states) or a
        square state matrix ``A``.
    state_names : sequence of str, optional
        State names (default: the model's labels, or ``x[0], x[1]...``).

    Returns
    -------
    list of dict
        One row per mode, complex pairs once (the eigenvalue with positive
        imaginary part), sorted by natural frequency. Keys: ``eigenvalue``
        (``[real, imag]`` [1/s]), ``frequency_hz`` (natural frequency
        ``|lambda| / 2 pi``), ``damped_frequency_hz`` (``Im lambda / 2 pi``),
        ``damping`` (``-Re lambda / |lambda|``), ``time_constant_s``
        (``-1 / Re lambda``, inf for a pole at the origin), ``oscillatory``
        (bool), ``dominant`` (name of the coordinate that participates most)
        and ``share`` (its participation, 0..1).

    Notes
    -----
    The dominant coordinate is read from the *participation factors*
    (Perez-Arriaga, Verghese and Schweppe, 1982),

    .. math:: p_{ki} = |v_{ki} \\, w_{ik}|, \\qquad W = V^{-1},

    of state ``k`` in mode ``i`` (right eigenvectors ``V``, left
    eigenvectors ``W``), normalised to sum to one over the states. Unlike a
    raw eigenvector entry they do not depend on the units of the states
    (metres against radians against MPa), and for a lightly damped
    mechanical system ``M q'' + K q = 0`` the summed participation of a
    coordinate and its rate equals its share of the modal kinetic energy,
    ``M_jj phi_j^2 / (phi^T M phi)``. A coordinate ``q`` and its rate ``dq``
    (or ``z_<x>`` and ``v_<x>``) are counted together; other states (pressures, valve openings) count on
    their own, so a force-loop mode is dominated by its pressure state.
    """
    import control

    if isinstance(sys_or_A, control.StateSpace):
        A = np.asarray(sys_or_A.A, dtype=float)
        names = list(state_names or sys_or_A.state_labels)
    else:
        A = np.asarray(sys_or_A, dtype=float)
        if A.ndim != 2 or A.shape[0] != A.shape[1]:
            raise ValueError(f"A must be a square matrix, got shape {A.shape}")
        names = list(state_names) if state_names is not None else [f"x[{i}]" for i in range(len(A))]
    if len(names) != A.shape[0]:
        raise ValueError(f"{len(names)} state names for {A.shape[0]} states")
    if not np.all(np.isfinite(A)):
        raise ValueError("A contains NaN or inf")
    lam, V = np.linalg.eig(A)
    W = np.linalg.inv(V)
    P = np.abs(V * W.T)                    # P[k, i] = |v_ki w_ik|
    P = P / P.sum(axis=0, keepdims=True)
    groups = [_coordinate(n, names) for n in names]
    coords = list(dict.fromkeys(groups))
    G = np.zeros((len(coords), len(lam)))
    for k, g in enumerate(groups):
        G[coords.index(g)] += P[k]
    tol = 1e-9 * max(1.0, float(np.max(np.abs(lam))))
    rows = []
    for i, l in enumerate(lam):
        if l.imag < -tol:
            continue
        oscillatory = bool(l.imag > tol)
        mag = abs(l)
        j = int(np.argmax(G[:, i]))
        rows.append({
            "eigenvalue": [float(l.real), float(l.imag) if oscillatory else 0.0],
            "frequency_hz": mag / (2 * math.pi),
            "damped_frequency_hz": (l.imag / (2 * math.pi)) if oscillatory else 0.0,
            "damping": (-l.real / mag) if mag > 0 else 1.0,
            "time_constant_s": (-1.0 / l.real) if l.real != 0 else math.inf,
            "oscillatory": oscillatory,
            "dominant": coords[j],
            "share": float(G[j, i]),
        })
    rows.sort(key=lambda r: (r["frequency_hz"], r["eigenvalue"][0]))
    return rows


def format_modal_table(rows: Sequence[Mapping[str, Any]]) -> str:
    """Plain-text table of :func:`modal_table` rows.

    Parameters
    ----------
    rows : sequence of mapping
        Rows from :func:`modal_table`.

    Returns
    -------
    str
    """
    lines = [f"{'mode':>4} {'eigenvalue [1/s]':>24} {'f_n [Hz]':>9} {'zeta':>7} "
             f"{'tau [s]':>9}  dominant (share)"]
    for k, r in enumerate(rows, 1):
        re, im = r["eigenvalue"]
        ev = f"{re:.4g} {'+' if im >= 0 else '-'} {abs(im):.4g}j" if r["oscillatory"] \
            else f"{re:.4g}"
        lines.append(f"{k:>4} {ev:>24} {r['frequency_hz']:>9.3f} {r['damping']:>7.3f} "
                     f"{r['time_constant_s']:>9.4g}  {r['dominant']} ({r['share']:.2f})")
    return "\n".join(lines)
