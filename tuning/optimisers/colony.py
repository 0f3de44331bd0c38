"""The canonical Artificial Bee Colony (ABC), for one or several lock-step colonies.

:class:`ABCSolver` is the ABC back end of :func:`tuning.optimisers.driver.minimize`
(``optimiser="abc"``), in the manner of scipy's ``DifferentialEvolutionSolver``: it owns the
colonies' state, advances them a cycle at a time (:meth:`ABCSolver.step`), and takes all its
randomness from one :class:`numpy.random.Generator`. The algorithm is Karaboga's basic ABC as
in his reference C code (the reading recorded in docs/abc.md): FS food sources, FS employed
bees, FS onlookers, at most one scout per cycle; docs/abc.md describes it with the equations
and the order of the random draws.

Two extensions serve the suspension tuning:

* **lock-step colonies** (K colonies): K independent colonies advance
  together and share every objective call; at each bee index the K
  candidates (one per colony) go to the objective together, which returns K
  costs, and colony k judges its candidate by cost k only;
* **resumable state**: the complete optimiser state, generator included, is
  an :class:`ABCState` (:mod:`tuning.optimisers.state`) with ``to_dict()`` /
  ``from_dict()`` (plain JSON); :meth:`ABCSolver.restore` continues a run bit for bit.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from model.workbench.validation import require_choice, require_int, require_real

from tuning.optimisers.problem import Problem
from tuning.optimisers.state import ABCState, plain_copy, readonly_copy

__all__ = ["ABCSolver", "abc_fitness", "onlooker_probabilities", "ONLOOKER_SCHEMES",
           "UPDATE_MODES", "FITNESS_NAMES", "DEFAULT_FOOD_SOURCES", "DEFAULT_CYCLES",
           "MIN_FOOD_SOURCES", "MIN_COLONIES", "check_limit"]

#: Valid values of ``onlooker``: eq. (16) roulette, or the reference code's rule.
ONLOOKER_SCHEMES: tuple[str, ...] = ("roulette", "karaboga")
#: Valid values of ``update``.
UPDATE_MODES: tuple[str, ...] = ("batch", "sequential")
#: Valid names for ``fitness`` (a callable is accepted too).
FITNESS_NAMES: tuple[str, ...] = ("standard",)
#: Default number of food sources FS (colony 40 = 20 employed + 20 onlookers, Table 2).
DEFAULT_FOOD_SOURCES: int = 20
#: Default maximum cycle number MCN (Table 2).
DEFAULT_CYCLES: int = 30
#: Smallest number of food sources: a move needs a neighbour k != i (eq. 15).
MIN_FOOD_SOURCES: int = 2
#: Smallest number of lock-step colonies.
MIN_COLONIES: int = 1

FitnessFunction = Callable[[NDArray[np.float64]], NDArray[np.float64]]


# --------------------------------------------------------------------------
# eqs. (13) and (16)
# --------------------------------------------------------------------------
def abc_fitness(cost: ArrayLike) -> NDArray[np.float64]:
    r"""Fitness (nectar amount) of a cost, eq. (13).

    .. math::

        \mathrm{fit} = \begin{cases} 1/(1 + f) & f \ge 0 \\ 1 + |f| & f < 0 \end{cases}

    A non-finite cost (NaN, +-inf: a diverged simulation) has fitness 0, worse
    than any finite cost.

    Parameters
    ----------
    cost : array_like
        Objective values ``f``.

    Returns
    -------
    ndarray
        Fitness, same shape as ``cost``, in ``[0, inf)``; larger is better.
    """
    f = np.asarray(cost, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        fit = np.where(f >= 0.0, 1.0 / (1.0 + f), 1.0 - f)
    return np.where(np.isfinite(f), fit, 0.0)


def onlooker_probabilities(fitness: ArrayLike, scheme: str = "roulette") -> NDArray[np.float64]:
    r"""Probability with which the onlooker sweep picks each food source.

    Parameters
    ----------
    fitness : array_like, shape (..., FS)
        Fitness of the food sources (non-negative), sources along the last axis.
    scheme : {"roulette", "karaboga"}
        ``"roulette"``: eq. (16), :math:`p_i = \mathrm{fit}_i / \sum_m \mathrm{fit}_m`.
        ``"karaboga"``: the reference C code's
        :math:`p_i = 0.9\,\mathrm{fit}_i / \max_m \mathrm{fit}_m + 0.1`.

    Returns
    -------
    ndarray, shape (..., FS)
        The probabilities.  When every fitness of a colony is 0 (every cost
        non-finite) the sources are treated as equally fit: ``1/FS`` each for
        ``"roulette"``, ``1`` each for ``"karaboga"``.
    """
    require_choice("onlooker", scheme, ONLOOKER_SCHEMES)
    fit = np.asarray(fitness, dtype=float)
    n = fit.shape[-1]
    if scheme == "roulette":
        total = fit.sum(axis=-1, keepdims=True)
        ok = total > 0.0
        return np.where(ok, fit / np.where(ok, total, 1.0), 1.0 / n)
    top = fit.max(axis=-1, keepdims=True)  # "karaboga"
    ok = top > 0.0
    return np.where(ok, 0.9 * fit / np.where(ok, top, 1.0) + 0.1, 1.0)


def check_limit(limit: Any, name: str = "limit") -> Any:
    """An abandonment limit: a number > 0, ``math.inf`` allowed (no scouts).

    Returns ``limit`` unchanged; raises :class:`ValueError` naming ``name``
    otherwise.

    Parameters
    ----------
    limit : float
        The abandonment limit [trials].
    name : str
        Its name in the error message.

    Returns
    -------
    float
        ``limit`` unchanged.
    """
    v = require_real(name, limit)
    if math.isnan(v) or v <= 0:
        raise ValueError(f"{name} must be positive (inf: no scouts), got {v}")
    return limit


# --------------------------------------------------------------------------
# the optimiser
# --------------------------------------------------------------------------
class ABCSolver:
    r"""The canonical ABC over the K lock-step colonies of a :class:`Problem`.

    Made by :func:`tuning.optimisers.driver.minimize` (``optimiser="abc"``), which starts or
    restores it and calls :meth:`step` until :meth:`has_next` is False.

    Parameters
    ----------
    problem : Problem
        The objective and the bounds of the K colonies, D dimensions each.
    n_food : int
        FS, the number of food sources = employed bees = onlookers (>= 2).
    max_cycles : int
        MCN, the number of cycles (>= 0).
    limit : float, optional
        Abandonment limit [trials]: a source whose counter reaches ``limit`` may be
        scouted.  Default ``n_food * D`` (eq. 18: onlookers x D).  ``math.inf``
        disables scouts.
    onlooker : {"roulette", "karaboga"}, optional
        Onlooker probabilities: eq. (16) or the reference code's
        ``0.9 fit / max(fit) + 0.1``; see :func:`onlooker_probabilities`.
    update : {"sequential", "batch"}, optional
        ``"sequential"`` (the original): each candidate is evaluated and
        greedily accepted before the next bee moves.  ``"batch"``: the FS
        candidates of a phase are built from the population as it was at the
        start of the phase and evaluated together, then accepted in bee order.
        With a vectorised objective the initial population and, with ``"batch"``,
        each phase go in one call of FS candidate sets; sequential moves and scouts
        go one set a call.  Results do not depend on the vectorisation, only
        ``n_calls`` does.
    fitness : "standard" or callable, optional
        Cost-to-fitness map: ``"standard"`` is eq. (13) (:func:`abc_fitness`);
        a callable must map an array of costs (+inf included) elementwise to
        non-negative fitness, larger is better.

    Raises
    ------
    ValueError
        For an invalid setting.

    Notes
    -----
    One cycle, for each colony (FS food sources :math:`x_i`, counters
    :math:`t_i`):

    1. *Employed bees*: for i = 1..FS, a candidate :math:`v_i` equal to
       :math:`x_i` except in one random dimension j,

       .. math:: v_{ij} = x_{ij} + \phi_{ij} (x_{ij} - x_{kj}),
                 \quad \phi_{ij} \sim U[-1, 1],\ k \ne i \text{ random},

       eq. (15), clipped to the bounds.  Greedy selection: :math:`v_i`
       replaces :math:`x_i` if its fitness (eq. 13) is larger (ties keep
       :math:`x_i`); :math:`t_i` is reset on success, else incremented.
    2. *Onlookers*: probabilities :math:`p_i` from the fitness after the
       employed phase (eq. 16, or the reference rule).  As in the reference
       code, the sources are swept cyclically, i = 1, 2, ..., FS, 1, 2, ...,
       and source i receives an onlooker when a fresh U[0, 1) draw is below
       :math:`p_i`, until FS onlookers are placed; each makes the move of
       step 1 from its source, with the same greedy selection and counter
       update.  In the long run source i is chosen in proportion to
       :math:`p_i`.
    3. The best source so far is memorised.
    4. *Scout*: the source with the largest counter (the first on ties), if
       its counter is >= ``limit`` (the reference code's test), is replaced
       by a uniform random point (eq. 17), evaluated, counter 0.  At most one
       per colony and cycle.  The best is memorised again, so a scout found
       in the last cycle counts (the reference code would only look at it in
       the following cycle).

    Budget per colony: FS initial evaluations + 2 FS per cycle + 1 per scout;
    with FS = 20 and 30 cycles, 20 + 30 x 40 = 1220 without scouts.  With K
    colonies a cycle in which some colony scouts costs one objective
    evaluation, in which the colonies without a scout evaluate their best so
    far and ignore the cost.

    Random draws, all from the one generator, in this order: initial
    population ``random((K, FS, D))``; per cycle, employed moves
    ``integers(0, D, (FS, K))`` (j), ``integers(0, FS - 1, (FS, K))``
    (neighbour, shifted past i), ``uniform(-1, 1, (FS, K))`` (phi); onlooker
    sweeps, colony by colony, ``random(FS)`` per sweep (the unused rest of the
    last sweep is discarded); onlooker moves as for the employed bees; scouts
    ``random((n_scouting, D))``.  All draws of a phase are made before its
    first evaluation, so ``"sequential"`` and ``"batch"`` use the same random
    numbers and differ only in which population a move reads.

    With K colonies the draws interleave, so a lock-step colony does not
    repeat the run it would make alone with the same seed; statistically it
    is the same algorithm.

    References
    ----------
    .. [1] D. Karaboga, "An idea based on honey bee swarm for numerical
       optimization", Technical Report TR06, Erciyes University, Engineering
       Faculty, Computer Engineering Department, 2005.
    .. [2] D. Karaboga and B. Basturk, "A powerful and efficient algorithm for
       numerical function optimization: artificial bee colony (ABC)
       algorithm", J. Global Optim. 39 (2007) 459-471,
       doi:10.1007/s10898-007-9149-x.
    .. [3] D. Karaboga and B. Basturk Akay, ABC reference implementation in C
       (abc.c), Erciyes University, 2009.
    """

    def __init__(self, problem: Problem, *, n_food: int = DEFAULT_FOOD_SOURCES,
                 max_cycles: int = DEFAULT_CYCLES, limit: float | None = None,
                 onlooker: str = "roulette", update: str = "sequential",
                 fitness: str | FitnessFunction = "standard") -> None:
        FS = require_int("n_food", n_food, MIN_FOOD_SOURCES)
        self.max_cycles = require_int("max_cycles", max_cycles, 0)
        require_choice("onlooker", onlooker, ONLOOKER_SCHEMES)
        require_choice("update", update, UPDATE_MODES)
        if callable(fitness):
            fit_fun, fit_name = fitness, "custom"
        elif fitness in FITNESS_NAMES:
            fit_fun, fit_name = abc_fitness, str(fitness)
        else:
            raise ValueError(f"fitness must be one of {FITNESS_NAMES} or a callable, got {fitness!r}")
        self.problem = problem
        self.lo, self.hi = problem.lower, problem.upper
        self.K, self.D = self.lo.shape
        if limit is None:
            lim: float = FS * self.D
        else:
            limit = check_limit(limit)
            lim = limit if math.isinf(limit) else (int(limit) if float(limit).is_integer() else float(limit))
        self.FS = FS
        self.limit, self.onlooker, self.update, self.fitness = lim, onlooker, update, fit_fun
        self.config = {"n_food": FS, "n_colonies": self.K, "dim": self.D,
                       "lower": readonly_copy(self.lo), "upper": readonly_copy(self.hi),
                       "limit": lim, "onlooker": onlooker, "update": update, "fitness": fit_name}
        self.cols = np.arange(self.K)

    # ---------------------------------------------------------- set-up
    def start(self, seed: int | np.random.Generator | np.random.SeedSequence | None) -> None:
        """Draw and evaluate the initial food sources (eq. 17): cycle 0.

        Parameters
        ----------
        seed : int, SeedSequence, Generator or None
            Passed to :func:`numpy.random.default_rng`; the one source of randomness (a
            Generator passed in is used, and advanced, as is).
        """
        K, FS, D = self.K, self.FS, self.D
        self.rng = rng = np.random.default_rng(seed)
        self.problem.nfev = self.problem.n_calls = 0
        self.n_evaluations = np.zeros(K, np.int64)
        self.n_scouts = np.zeros(K, np.int64)
        self.n_nonfinite = np.zeros(K, np.int64)
        # eq. (17), draw 1: one rng.random((K, FS, D)) for all initial sources
        span = self.hi - self.lo
        self.pop = self.lo[:, None, :] + rng.random((K, FS, D)) * span[:, None, :]
        cost, bad = self.problem.evaluate(self.pop.transpose(1, 0, 2))  # (FS, K)
        self.costs = np.ascontiguousarray(cost.T)
        self.fit = self.fitness(self.costs)
        self.n_nonfinite += bad.sum(axis=0)
        self.n_evaluations += FS
        self.trials = np.zeros((K, FS), np.int64)
        self.best_f = np.full(K, math.inf)
        self.best_x = self.pop[:, 0, :].copy()
        self._memorise()
        self.cycle = 0
        self.history = [self.best_f.copy()]

    def restore(self, state: ABCState | Mapping[str, Any]) -> None:
        """Continue from a state of a run with the same settings (its cycle and generator).

        Parameters
        ----------
        state : ABCState or dict
            From :meth:`snapshot` (a callback's or a result's), or its ``to_dict()``.

        Raises
        ------
        ValueError
            If the state is damaged or was made with other settings (``max_cycles`` aside).
        """
        s = state if isinstance(state, ABCState) else ABCState.from_dict(state)
        _check_config(s.config, self.config)
        self.pop = np.array(s.population, dtype=float)
        self.costs = np.array(s.costs, dtype=float)
        self.fit = self.fitness(self.costs)
        self.trials = np.array(s.trials, dtype=np.int64)
        self.best_x = np.array(s.best_x, dtype=float)
        self.best_f = np.array(s.best_f, dtype=float)
        self.cycle = int(s.cycle)
        self.problem.nfev, self.problem.n_calls = int(s.nfev), int(s.n_calls)
        self.n_evaluations = np.array(s.n_evaluations, dtype=np.int64)
        self.n_scouts = np.array(s.n_scouts, dtype=np.int64)
        self.n_nonfinite = np.array(s.n_nonfinite, dtype=np.int64)
        self.history = [np.array(h, dtype=float) for h in s.history]
        name = s.rng_state.get("bit_generator") if isinstance(s.rng_state, Mapping) else None
        bitgen_cls = getattr(np.random, name, None) if isinstance(name, str) else None
        if bitgen_cls is None or not (isinstance(bitgen_cls, type)
                                      and issubclass(bitgen_cls, np.random.BitGenerator)):
            raise ValueError(f"state's bit generator {name!r} is not a bit generator of "
                             "numpy.random")
        bitgen = bitgen_cls()
        try:
            bitgen.state = plain_copy(s.rng_state)
        except (TypeError, ValueError, KeyError, OverflowError) as exc:
            raise ValueError(f"state's generator state is not a valid {name} state ({exc})"
                             ) from None
        self.rng = np.random.Generator(bitgen)

    def snapshot(self) -> ABCState:
        """The complete state after the last cycle, a read-only copy.

        Returns
        -------
        ABCState
            What :meth:`restore` continues from.
        """
        return ABCState(
            population=readonly_copy(self.pop),
            costs=readonly_copy(self.costs),
            trials=readonly_copy(self.trials),
            best_x=readonly_copy(self.best_x),
            best_f=readonly_copy(self.best_f),
            cycle=self.cycle,
            nfev=self.problem.nfev,
            n_calls=self.problem.n_calls,
            n_evaluations=readonly_copy(self.n_evaluations),
            n_scouts=readonly_copy(self.n_scouts),
            n_nonfinite=readonly_copy(self.n_nonfinite),
            history=readonly_copy(np.array(self.history, dtype=float).reshape(-1, self.K)),
            rng_state=plain_copy(self.rng.bit_generator.state),
            config=self.config,
        )

    # ---------------------------------------------------------- one cycle
    def _draw_moves(self, src: NDArray[np.int64]) -> tuple[NDArray[Any], NDArray[Any], NDArray[Any]]:
        """Dimension j, neighbour k != i and phi for each (bee, colony)."""
        shape = src.shape  # (FS, K)
        j = self.rng.integers(0, self.D, size=shape)
        m = self.rng.integers(0, self.FS - 1, size=shape)
        nb = m + (m >= src)  # uniform over the FS - 1 other sources
        phi = self.rng.uniform(-1.0, 1.0, size=shape)
        return j, nb, phi

    def _sweep(self, p: NDArray[np.float64]) -> NDArray[np.int64]:
        """Sources chosen by the reference code's onlooker loop (FS of them, in order)."""
        chosen: list[NDArray[np.int64]] = []
        placed = 0
        while placed < self.FS:
            hit = np.flatnonzero(self.rng.random(self.FS) < p)
            chosen.append(hit)
            placed += hit.size
        return np.concatenate(chosen)[: self.FS]

    def _phase(self, src: NDArray[np.int64], j: NDArray[Any], nb: NDArray[Any], phi: NDArray[Any]) -> None:
        """Employed or onlooker phase: FS moves per colony, eq. (15), greedy selection."""
        cols = self.cols
        if self.update == "sequential":
            for t in range(self.FS):
                i, jj = src[t], j[t]
                V = self.pop[cols, i, :]  # fancy index: a copy, (K, D)
                xij = V[cols, jj]
                v = xij + phi[t] * (xij - self.pop[cols, nb[t], jj])
                V[cols, jj] = np.clip(v, self.lo[cols, jj], self.hi[cols, jj])
                cost, bad = self.problem.evaluate(V[None])
                self._greedy(i, V, cost[0], bad[0])
        else:
            P0 = self.pop.copy()
            c2 = cols[None, :]
            V = P0[c2, src, :]  # (FS, K, D)
            xij = P0[c2, src, j]
            v = xij + phi * (xij - P0[c2, nb, j])
            V[np.arange(self.FS)[:, None], c2, j] = np.clip(v, self.lo[c2, j], self.hi[c2, j])
            cost, bad = self.problem.evaluate(V)
            for t in range(self.FS):
                self._greedy(src[t], V[t], cost[t], bad[t])

    def _greedy(self, i: NDArray[Any], V: NDArray[Any], cost: NDArray[Any], bad: NDArray[Any]) -> None:
        cols = self.cols
        new_fit = self.fitness(cost)
        win = new_fit > self.fit[cols, i]  # ties keep the old
        kw, iw = cols[win], i[win]
        self.pop[kw, iw] = V[win]
        self.costs[kw, iw] = cost[win]
        self.fit[kw, iw] = new_fit[win]
        self.trials[kw, iw] = 0
        self.trials[cols[~win], i[~win]] += 1
        self.n_nonfinite += bad
        self.n_evaluations += 1

    def _memorise(self) -> None:
        i = np.argmin(self.costs, axis=1)  # first of equal minima, as the reference code
        f = self.costs[self.cols, i]
        better = f < self.best_f
        self.best_f[better] = f[better]
        self.best_x[better] = self.pop[self.cols[better], i[better]]

    def _scouts(self) -> None:
        """At most one scout per colony: the largest counter, if >= limit, eq. (17)."""
        cols = self.cols
        i = np.argmax(self.trials, axis=1)  # first of equal maxima
        scouting = self.trials[cols, i] >= self.limit
        if not scouting.any():
            return
        ks = cols[scouting]
        V = self.best_x.copy()  # colonies without a scout ride along with their best
        V[ks] = self.lo[ks] + self.rng.random((ks.size, self.D)) * (self.hi[ks] - self.lo[ks])
        cost, bad = self.problem.evaluate(V[None])
        self.pop[ks, i[ks]] = V[ks]
        self.costs[ks, i[ks]] = cost[0, ks]
        self.fit[ks, i[ks]] = self.fitness(cost[0, ks])
        self.trials[ks, i[ks]] = 0
        self.n_scouts[ks] += 1
        self.n_evaluations[ks] += 1
        self.n_nonfinite[ks] += bad[0, ks]

    def has_next(self) -> bool:
        """Whether a cycle is left (fewer than ``max_cycles`` done).

        Returns
        -------
        bool
            True while :meth:`step` has a cycle to run.
        """
        return self.cycle < self.max_cycles

    def step(self) -> None:
        """One cycle: employed bees, onlookers, memorising, at most one scout per colony."""
        FS, K = self.FS, self.K
        # employed bees: bee t works on source t
        src = np.broadcast_to(np.arange(FS)[:, None], (FS, K))
        self._phase(src, *self._draw_moves(src))
        # onlooker bees: probabilities from the sources after the employed phase
        p = onlooker_probabilities(self.fit, self.onlooker)
        src = np.stack([self._sweep(p[k]) for k in range(K)], axis=1)
        self._phase(src, *self._draw_moves(src))
        self._memorise()
        self._scouts()
        self._memorise()
        self.cycle += 1
        self.history.append(self.best_f.copy())

    def message(self, stopped: bool) -> str:
        """Why the run ended.

        Parameters
        ----------
        stopped : bool
            Whether the callback stopped it.

        Returns
        -------
        str
            The message, saying too whether some colony found no finite cost.
        """
        if stopped:
            message = f"Stopped by the callback after cycle {self.cycle}."
        elif self.cycle > self.max_cycles:
            message = (f"State was already at cycle {self.cycle} > max_cycles = "
                       f"{self.max_cycles}; nothing done.")
        else:
            message = f"Maximum number of cycles reached ({self.max_cycles})."
        if not np.all(np.isfinite(self.best_f)):
            message += " No finite cost found" + ("." if self.K == 1 else " by some colony.")
        return message


def _check_config(have: Mapping[str, Any], want: Mapping[str, Any]) -> None:
    for key in ("n_food", "n_colonies", "dim", "limit", "onlooker", "update", "fitness"):
        if have.get(key) != want[key]:
            raise ValueError(
                f"state was made with {key} = {have.get(key)!r}, but this run has {want[key]!r}"
            )
    for key in ("lower", "upper"):
        a, b = np.asarray(have[key], float), np.asarray(want[key], float)
        if a.shape != b.shape or not np.array_equal(a, b):
            raise ValueError(f"state was made with other bounds ({key} differs)")
