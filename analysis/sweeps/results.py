r"""The numbers of a sweep: per-point costs and the result of a whole run.

The cost of one run is the paper's eq. (20) summed over the samples,
:func:`model.evaluation.metrics.eq20_cost`,

.. math::

    J = \frac{1}{2} \sum_{k=0}^{N-1} \sum_{i=1}^{5} z_i(t_k)^2
      = \frac{1}{2 h} \sum_{i=1}^{5} \mathrm{ISE}_i  \quad [\mathrm{m}^2],

with ``z_5`` the seat or the body under it (:data:`analysis.sweeps.spec.POINT5_SIGNALS`);
``docs/sweeps.md`` records the choice.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

import numpy as np

from model.evaluation.metrics import eq20_cost
from analysis.sweeps.spec import MONTE_CARLO, POINT5_SIGNALS, SIGNALS, SweepSpec, check_point5
from analysis.sweeps.stats import monte_carlo_stats, seed_groups, seeds_spread

__all__ = ["SweepCosts", "SweepsResult"]


@dataclass(frozen=True)
class SweepCosts:
    """Costs of one contender over the points of one sweep.

    Attributes
    ----------
    sweep, contender : str
        The sweep's and the contender's names.
    h : float
        Step of the runs [s].
    ise : ndarray, shape (n, 6)
        ``sum h s^2`` of each of :data:`SIGNALS` [m^2 s]; ``inf`` for a
        rejected run.
    peak : ndarray, shape (n, 6)
        Peak ``|s|`` [m].
    pressure_ratio : ndarray, shape (n,)
        Largest ``|P_L| / P_s`` [-] (0 for the passive vehicle).
    saturated_fraction, clamped_fraction : ndarray, shape (n,)
        Fraction of the steps with a saturated valve / a floored square root.
    diverged : ndarray of bool, shape (n,)
        Runaway or non-finite runs: the only rejection.
    relief_fraction, stop_fraction, airborne_fraction : ndarray, shape (n,)
        Fraction of the steps with any relief valve open, any suspension on
        a stop, any wheel off the road (docs/model.md, limits).
    at_rest : ndarray of bool, shape (n,)
        The run started at the contender's rest state for its parameters
        (:mod:`analysis.sweeps.rest`); False: it did not settle, the run
        started from the zero state.
    wall_time : float
        Time spent computing [s] (0 when read from the cache).
    cached : bool
        Read from the cache.
    """

    sweep: str
    contender: str
    h: float
    ise: np.ndarray
    peak: np.ndarray
    pressure_ratio: np.ndarray
    saturated_fraction: np.ndarray
    clamped_fraction: np.ndarray
    diverged: np.ndarray
    relief_fraction: np.ndarray | None = None
    stop_fraction: np.ndarray | None = None
    airborne_fraction: np.ndarray | None = None
    at_rest: np.ndarray | None = None
    wall_time: float = 0.0
    cached: bool = False

    def __post_init__(self) -> None:
        n = np.shape(self.diverged)
        for name in ("relief_fraction", "stop_fraction", "airborne_fraction"):
            value = getattr(self, name)
            object.__setattr__(self, name, np.zeros(n) if value is None
                               else np.asarray(value, float))
        object.__setattr__(self, "at_rest", np.ones(n, bool) if self.at_rest is None
                           else np.asarray(self.at_rest, bool))

    @property
    def rejected(self) -> np.ndarray:
        """Diverged runs (their J is inf)."""
        return np.asarray(self.diverged, bool)

    def J(self, point5: str = "seat") -> np.ndarray:
        r"""Eq. (20) summed over the samples, :func:`model.evaluation.metrics.eq20_cost` [m^2];
        ``inf`` for a rejected run.

        Parameters
        ----------
        point5 : {"seat", "body"}
            The fifth point: the seat ``z_us5`` or the body under it ``z_s5``.

        Returns
        -------
        ndarray, shape (n,)
            J of each point [m^2].
        """
        check_point5(point5)
        cols = [SIGNALS.index(n) for n in SIGNALS[:4] + (POINT5_SIGNALS[point5],)]
        J = eq20_cost(self.ise[:, cols], self.h)
        return np.where(self.rejected | ~np.isfinite(J), np.inf, J)

    def to_dict(self) -> dict[str, Any]:
        """JSON-able arrays (``inf`` as the string "inf", by :func:`model.workbench.files.jsonable`).

        Returns
        -------
        dict
        """
        return {"sweep": self.sweep, "contender": self.contender, "h": self.h,
                "ise": self.ise, "peak": self.peak, "pressure_ratio": self.pressure_ratio,
                "saturated_fraction": self.saturated_fraction,
                "clamped_fraction": self.clamped_fraction,
                "diverged": self.diverged.tolist(), "relief_fraction": self.relief_fraction,
                "stop_fraction": self.stop_fraction, "airborne_fraction": self.airborne_fraction,
                "at_rest": self.at_rest.tolist(), "wall_time": self.wall_time}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], cached: bool = True) -> "SweepCosts":
        """Inverse of :meth:`to_dict` (reads the string "inf" back as ``inf``).

        Parameters
        ----------
        data : mapping
            From :meth:`to_dict`.
        cached : bool
            Mark the costs as read from the cache.

        Returns
        -------
        SweepCosts
        """
        def f(k: str) -> np.ndarray:
            return np.array(data[k], dtype=float)  # NumPy parses "inf"
        return cls(sweep=data["sweep"], contender=data["contender"], h=float(data["h"]),
                   ise=f("ise").reshape(-1, len(SIGNALS)),
                   peak=f("peak").reshape(-1, len(SIGNALS)),
                   pressure_ratio=f("pressure_ratio"), saturated_fraction=f("saturated_fraction"),
                   clamped_fraction=f("clamped_fraction"),
                   diverged=np.array(data["diverged"], bool),
                   relief_fraction=f("relief_fraction"), stop_fraction=f("stop_fraction"),
                   airborne_fraction=f("airborne_fraction"),
                   at_rest=np.array(data["at_rest"], bool),
                   wall_time=float(data.get("wall_time", 0.0)), cached=cached)

    @classmethod
    def concatenate(cls, parts: Sequence["SweepCosts"]) -> "SweepCosts":
        """Join the costs of consecutive point ranges of one sweep.

        Parameters
        ----------
        parts : sequence of SweepCosts
            The ranges, in point order.

        Returns
        -------
        SweepCosts
            Every point; ``wall_time`` is the sum of the parts'.
        """
        first = parts[0]

        def cat(k: str) -> np.ndarray:
            return np.concatenate([getattr(p, k) for p in parts])
        return cls(first.sweep, first.contender, first.h, cat("ise"), cat("peak"),
                   cat("pressure_ratio"), cat("saturated_fraction"), cat("clamped_fraction"),
                   cat("diverged"), cat("relief_fraction"), cat("stop_fraction"),
                   cat("airborne_fraction"), cat("at_rest"),
                   wall_time=float(sum(p.wall_time for p in parts)))


@dataclass(frozen=True)
class SweepsResult:
    """All sweeps of a run.

    Attributes
    ----------
    specs : tuple of SweepSpec
        The sweeps run (:func:`analysis.sweeps.define.define_sweeps`).
    contenders : tuple of str
        Contender names, in legend order.
    provenance : dict
        Contender name -> :meth:`ContenderSpec.provenance`.
    costs : dict
        Sweep name -> contender name -> :class:`SweepCosts`.
    settings : dict
        :class:`SweepSettings` (when given) and how the run was made.
    versions : dict
        :func:`model.workbench.files.package_versions`.
    notes : tuple of str
        Remarks for the reader (e.g. which centres ABCF uses).
    wall_time : float
        Wall time of :func:`analysis.sweeps.run_sweeps` [s].
    point5 : str
        Reading of eq. (20)'s fifth point ("seat" or "body").
    """

    specs: tuple[SweepSpec, ...]
    contenders: tuple[str, ...]
    provenance: dict
    costs: dict
    settings: dict = field(default_factory=dict)
    versions: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    wall_time: float = 0.0
    point5: str = "seat"

    def spec(self, name: str) -> SweepSpec:
        """The specification of a sweep.

        Parameters
        ----------
        name : str
            The sweep's name.

        Returns
        -------
        SweepSpec
        """
        for s in self.specs:
            if s.name == name:
                return s
        raise ValueError(f"no sweep {name!r} in this result; it has "
                         + ", ".join(s.name for s in self.specs))

    def J(self, sweep: str, contender: str) -> np.ndarray:
        """Cost of eq. (20) of one contender along one sweep [m^2] (inf: rejected).

        Parameters
        ----------
        sweep : str
            The sweep's name.
        contender : str
            The contender's name.

        Returns
        -------
        ndarray
            J of each point [m^2], with the result's :attr:`point5`.
        """
        return self.costs[sweep][contender].J(self.point5)

    def to_dict(self) -> dict[str, Any]:
        """Everything in ``sweeps.json``.

        Returns
        -------
        dict
        """
        sweeps = {}
        for s in self.specs:
            costs = self.costs[s.name]
            entry = s.to_dict()
            entry["J"] = {c: self.J(s.name, c) for c in costs}
            entry["J_body_point5"] = {c: k.J("body") for c, k in costs.items()}
            entry["J_seat_point5"] = {c: k.J("seat") for c, k in costs.items()}
            entry["rejected"] = {c: k.rejected.tolist() for c, k in costs.items()}
            entry["runs"] = {c: k.to_dict() for c, k in costs.items()}
            entry["cached"] = {c: k.cached for c, k in costs.items()}
            sweeps[s.name] = entry
        out = {"cost": "J = 0.5 * sum over samples of sum_i z_i^2 (eq. 20), z = z_s1..z_s4 and "
                       f"{POINT5_SIGNALS[self.point5]}; J = 0.5 * ISE / h [m^2]",
               "point5": self.point5, "signals": list(SIGNALS), "contenders": list(self.contenders),
               "provenance": self.provenance, "settings": self.settings,
               "versions": self.versions, "notes": list(self.notes),
               "wall_time_s": self.wall_time, "sweeps": sweeps}
        if any(s.name == MONTE_CARLO for s in self.specs):
            out["monte_carlo"] = monte_carlo_stats(self)
        groups = seed_groups(self)
        if groups:
            out["seed_groups"] = groups
            out["seeds_spread"] = seeds_spread(self)
        return out
