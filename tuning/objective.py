"""The tuning objective: candidate centres to closed-loop costs, counted (docs/tuning.md).

:class:`TuningObjective` scores the candidates of the colonies of :func:`tuning.tune.tune`
on the compiled closed loop of :mod:`tuning.closed_loop` (or the LQR's loop), by the
paper's normalised ISE or a composite cost (:mod:`tuning.costs`), and counts the
simulations and the rejected runs.
"""

from __future__ import annotations

from typing import Any, Callable

import numpy as np

from model.controllers.abcf import N_CENTRES, N_CONTROLLERS
from model.compute.batch import DEFAULT_WORKERS
from model.workbench.files import jsonable

from tuning.closed_loop import TrainingLoop
from tuning.costs import CompositeCost
from tuning.settings import TuningSettings, expand_centres

__all__ = ["TuningObjective"]


class TuningObjective:
    """Maps ABC candidates to closed-loop costs, counting what happens.

    Colony ``g`` tunes the controllers of group ``g`` (one controller each, or
    the left/right pairs with ``symmetric``) and is judged by the mean
    normalised ISE of its group. :meth:`search_space` gives the function ABC
    minimises in the settings' mode; :meth:`score` is how a set of centres is
    costed (:class:`tuning.online.OnlineObjective` replaces it by the next
    training period); :meth:`state` and :meth:`restore` are its part of a
    checkpoint.

    Parameters
    ----------
    loop : TrainingLoop or LQRTrainingLoop
        The compiled training loop.
    settings : TuningSettings
        The run's settings.
    workers : int
        Threads for the batches of a composite cost.
    """

    def __init__(self, loop: TrainingLoop, settings: TuningSettings,
                 workers: int = DEFAULT_WORKERS) -> None:
        self.loop = loop
        self.s = settings
        self.groups = settings.groups
        self.passive = loop.passive_ise()
        self.composite = (CompositeCost(loop, settings.cost, settings.training, workers)
                          if settings.composite else None)
        self.scale = self.passive if settings.objective == "normalised" else np.ones(N_CONTROLLERS)
        self.counts = {"simulations": 0, "rejected": 0, "diverged": 0, "overpressure": 0}
        # cooperative mode: the colonies' best so far, as this objective has seen them
        self.coop_best = np.zeros((N_CONTROLLERS, N_CENTRES))
        self.coop_cost = np.full(len(self.groups), np.inf)
        self.unstable = 0

    def full(self, free: np.ndarray) -> np.ndarray:
        """(S, groups, n_free) free centres -> (S, 5, 7) centres.

        Parameters
        ----------
        free : ndarray, shape (S, groups, n_free)
            Free centres [N] of each group.

        Returns
        -------
        ndarray, shape (S, 5, 7)
            All the centres [N] (:func:`tuning.settings.expand_centres`).
        """
        return expand_centres(self.s, free)

    def search_space(self) -> tuple[Callable[[np.ndarray], np.ndarray], np.ndarray, int]:
        """What ABC minimises in the settings' mode.

        Returns
        -------
        fun : callable
            ``lockstep``/``cooperative`` (K colonies, (S, K, D) -> (S, K)), ``joint`` or the
            LQR's (one colony, (S, D) -> (S,)).
        bounds : ndarray, shape (D, 2)
            Of a centre [N] (LQR: of a log10 weight).
        n_colonies : int
            K, the number of colonies.
        """
        s = self.s
        lo, hi = s.bounds
        n_free, n_groups = len(s.free_centres), len(self.groups)
        if s.controller == "lqr":
            return self.lqr, s.lqr.bounds, 1
        if s.mode == "joint":
            return self.joint, np.tile([lo, hi], (n_groups * n_free, 1)), 1
        return ((self.lockstep if s.mode == "lockstep" else self.cooperative),
                np.tile([lo, hi], (n_free, 1)), n_groups)

    def best_centres(self, state: Any) -> np.ndarray:
        """The 5 x 7 centres [N] of a search state's best (LQR: its decision vector).

        Parameters
        ----------
        state : ABCState
            Or any object with ``best_x`` in the layout of :meth:`search_space`.

        Returns
        -------
        ndarray
            The centres, shape (5, 7) [N]; for the LQR the decision vector [log10 of the SI unit].
        """
        if self.s.controller == "lqr":
            return np.asarray(state.best_x, float).reshape(-1).copy()
        if self.s.mode == "joint":
            return self.full(state.best_x.reshape(1, len(self.groups), -1))[0]
        return self.full(state.best_x[None])[0]

    def _group_mean(self, cost: np.ndarray) -> np.ndarray:
        """(..., 5) costs per controller -> (..., groups) mean per group."""
        return np.stack([cost[..., list(m)].mean(axis=-1) for m in self.groups], axis=-1)

    def _score_composite(self, candidates: np.ndarray) -> np.ndarray:
        """(n, 5) composite costs (:class:`tuning.costs.CompositeCost`), counted."""
        cost, batch = self.composite.costs(list(candidates))
        # as on the paper's path, an unstable LQR design counts as simulated and diverged
        # (in every scenario): a candidate costs training.size simulations of the budget
        self.counts["simulations"] += batch.rejected.size
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.rejected.sum())
        self.unstable += int(batch.unstable.sum())
        return cost

    def score(self, centres: np.ndarray) -> np.ndarray:
        """Costs (S, 5) of S sets of 5 x 7 centres [N], counted (the one place a subclass
        changes how a candidate is simulated).

        Parameters
        ----------
        centres : ndarray, shape (S, 5, 7)
            Output centres [N] of the five controllers, one set per row.

        Returns
        -------
        ndarray, shape (S, 5)
            Each controller's cost: its ISE over the passive vehicle's (or raw [m^2 s]), or the
            composite cost; ``inf`` for a rejected run.
        """
        if self.composite is not None:
            return self._score_composite(centres)
        batch = self.loop.costs(centres)
        self.counts["simulations"] += centres.shape[0]
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.diverged.sum())
        self.counts["overpressure"] += int(batch.overpressure.sum())
        return batch.ise / self.scale

    def lockstep(self, X: np.ndarray) -> np.ndarray:
        """``lockstep``: row s's candidates of every colony simulated together.

        Parameters
        ----------
        X : ndarray, shape (S, K, n_free)
            Free centres [N] of each colony's candidate, row by row.

        Returns
        -------
        ndarray, shape (S, K)
            Each colony's cost: the mean over its controllers.
        """
        return self._group_mean(self.score(self.full(X)))

    def cooperative(self, X: np.ndarray) -> np.ndarray:
        """``cooperative``: each candidate simulated with the other colonies at their best.

        A candidate better than its colony's best so far becomes that best.

        Parameters
        ----------
        X : ndarray, shape (S, K, n_free)
            Free centres [N] of each colony's candidate, row by row.

        Returns
        -------
        ndarray, shape (S, K)
            Each colony's cost: the mean over its controllers.
        """
        S, G = X.shape[0], len(self.groups)
        cand = self.full(X)
        sets = np.repeat(self.coop_best[None, None], S * G, axis=0).reshape(
            S, G, N_CONTROLLERS, N_CENTRES)
        for g, members in enumerate(self.groups):
            sets[:, g, list(members)] = cand[:, list(members)]
        cost = self.score(sets.reshape(-1, N_CONTROLLERS, N_CENTRES)).reshape(
            S, G, N_CONTROLLERS)
        own = np.stack([cost[:, g, list(m)].mean(axis=-1) for g, m in enumerate(self.groups)],
                       axis=-1)
        for s in range(S):
            for g, members in enumerate(self.groups):
                if own[s, g] < self.coop_cost[g]:
                    self.coop_cost[g] = own[s, g]
                    self.coop_best[list(members)] = cand[s, list(members)]
        return own

    def joint(self, X: np.ndarray) -> np.ndarray:
        """``joint``: one colony over the free centres of every group.

        Parameters
        ----------
        X : ndarray, shape (S, groups x n_free)
            Free centres [N], group after group.

        Returns
        -------
        ndarray, shape (S,)
            The mean cost over the five controllers.
        """
        cand = self.full(X.reshape(X.shape[0], len(self.groups), -1))
        return self.score(cand).mean(axis=1)

    def lqr(self, X: np.ndarray) -> np.ndarray:
        """LQR candidates (log10 weights): mean normalised ISE; unstable designs cost inf
        and count as diverged simulations.

        Parameters
        ----------
        X : ndarray, shape (S, D)
            Decision vectors [log10 of the SI unit].

        Returns
        -------
        ndarray, shape (S,)
            The mean cost over the five controlled points.
        """
        if self.composite is not None:
            return self._score_composite(X).mean(axis=1)
        out = self.loop.costs(X)
        batch = out.batch
        self.counts["simulations"] += X.shape[0]
        self.counts["rejected"] += int(batch.rejected.sum())
        self.counts["diverged"] += int(batch.diverged.sum())
        self.counts["overpressure"] += int(batch.overpressure.sum())
        self.unstable += int(out.unstable.sum())
        return (batch.ise / self.scale).mean(axis=1)

    def state(self) -> dict:
        """The objective's part of a checkpoint.

        Returns
        -------
        dict
            ``counts``, the cooperative mode's bests ``coop_best`` [N] and ``coop_cost``, and
            the count of unstable LQR designs.
        """
        return {"counts": dict(self.counts), "coop_best": self.coop_best.tolist(),
                "coop_cost": jsonable(self.coop_cost), "unstable": int(self.unstable)}

    def restore(self, data: dict) -> None:
        """Continue from a checkpoint's objective state.

        Parameters
        ----------
        data : dict
            What :meth:`state` returned.
        """
        self.unstable = int(data.get("unstable", 0))
        self.counts = {k: int(v) for k, v in data["counts"].items()}
        self.coop_best = np.array(data["coop_best"], float)
        # +inf is written "inf" (model.workbench.files.jsonable); None is read as +inf too
        self.coop_cost = np.array([np.inf if c is None else float(c) for c in data["coop_cost"]])
