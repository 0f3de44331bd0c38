"""Integral costs of many runs at once, on several threads.

:class:`BatchCostRunner` compiles one :func:`model.integrator.make_cost_stepper`
chunk and evaluates a batch of runs (different roads, torques, parameter
sets or controller parameters) on a pool of threads: each run calls the
compiled chunk through CasADi's zero-copy ``Function.buffer()`` API, which
releases the GIL while the C code runs, and no trajectory is stored.
Converting inputs to ``DM`` for an ordinary call cost more than the
integration itself, and CasADi's ``map('thread')`` scaled worse
(docs/performance.md). A run that diverges stops early.
Runs that diverge or over-pressure are flagged, never raised.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Sequence

import casadi as ca
import numpy as np

from .compiled import CompileOptions, compile_function
from .dynamics import Plant
from .integrator import CHUNK_STEPS, Controller, make_cost_stepper
from .parameters import Parameters
from .roads import RoadProfile
from .simulation import disturbance_matrix, divergence_bounds
from .validation import require_int

__all__ = ["CostBatch", "BatchCostRunner", "DEFAULT_WORKERS"]

DEFAULT_WORKERS = 2
"""Default number of threads for batches of simulations (the machines have 2 cores)."""


@dataclass(frozen=True)
class CostBatch:
    """Costs of a batch of runs.

    Attributes
    ----------
    ise : ndarray, shape (n, k)
        Integral of each signal squared [unit^2 s] (``sum h s^2`` over the
        samples); ``inf`` for a rejected run.
    peak : ndarray, shape (n, k)
        Peak |signal|.
    pressure_ratio : ndarray, shape (n,)
        Largest ``|P_L| / P_s`` over the run (0 for a passive plant).
    saturated_steps, clamped_steps : ndarray, shape (n,)
        Steps with a saturated valve / a floored square root.
    diverged : ndarray of bool, shape (n,)
        Non-finite or runaway state.
    overpressure : ndarray of bool, shape (n,)
        ``|P_L| > P_s`` at some step (not physical: rejected).
    """

    ise: np.ndarray
    peak: np.ndarray
    pressure_ratio: np.ndarray
    saturated_steps: np.ndarray
    clamped_steps: np.ndarray
    diverged: np.ndarray
    overpressure: np.ndarray

    @property
    def rejected(self) -> np.ndarray:
        """Diverged or over-pressured runs."""
        return self.diverged | self.overpressure


def _broadcast(name: str, values, n: int) -> list:
    values = list(values)
    if len(values) == 1:
        return values * n
    if len(values) != n:
        raise ValueError(f"{name}: got {len(values)} values for a batch of {n}")
    return values


class BatchCostRunner:
    """Compiled cost chunk of a plant, optionally closed by a controller.

    Parameters
    ----------
    plant : Plant
    signals : casadi.Function
        ``(m) -> s``: the signals whose squares are integrated.
    controller : Controller, optional
    workers : int
        Threads for a batch.
    compile : CompileOptions, optional
    chunk_steps : int
        Steps per compiled chunk.
    name : str
        Prefix of the generated function names.
    """

    def __init__(self, plant: Plant, signals: ca.Function, controller: Controller | None = None,
                 workers: int = DEFAULT_WORKERS, compile: CompileOptions | None = None,
                 chunk_steps: int = CHUNK_STEPS, name: str = "batch_cost") -> None:
        workers = require_int("workers", workers, 1)
        self.plant = plant
        self.controller = controller
        self.workers = workers
        self.stepper = make_cost_stepper(plant, signals, controller, n_steps=chunk_steps,
                                         name=name)
        self.chunk = compile_function(self.stepper.chunk, compile)
        self._bound = divergence_bounds(plant.nx)

    def run(self, roads: RoadProfile | Sequence[RoadProfile],
            parameters: Parameters | Sequence[Parameters] | None = None,
            theta: np.ndarray | None = None, torque_x: float | Sequence[float] = 0.0,
            torque_y: float | Sequence[float] = 0.0) -> CostBatch:
        """Evaluate a batch of runs; every argument is one value or one per run.

        Parameters
        ----------
        roads : RoadProfile or sequence
            All on the same time grid.
        parameters : Parameters or sequence, optional
        theta : ndarray, shape (n_theta,) or (n, n_theta), optional
            Controller parameters (default: the controller's own).
        torque_x, torque_y : float or sequence of float
            Constant roll and pitch torques [N m].

        Returns
        -------
        CostBatch
        """
        roads = [roads] if isinstance(roads, RoadProfile) else list(roads)
        params = [parameters or Parameters()] if parameters is None or isinstance(
            parameters, Parameters) else list(parameters)
        n_th = self.controller.n_theta if self.controller else 0
        if theta is None:
            th = np.atleast_2d(np.asarray(self.controller.theta if self.controller else [],
                                          float)).reshape(1, n_th)
        else:
            th = np.asarray(theta, float)
            th = th.reshape(1, -1) if th.ndim == 1 else th
            if th.shape[1] != n_th:
                raise ValueError(f"theta must have {n_th} entries per run, got {th.shape[1]}")
        tx = np.atleast_1d(np.asarray(torque_x, float))
        ty = np.atleast_1d(np.asarray(torque_y, float))
        n = max(len(roads), len(params), th.shape[0], tx.size, ty.size)
        roads = _broadcast("roads", roads, n)
        params = _broadcast("parameters", params, n)
        th = np.asarray(_broadcast("theta", list(th), n))
        tx, ty = _broadcast("torque_x", tx, n), _broadcast("torque_y", ty, n)
        N = roads[0].t.size
        h = roads[0].dt
        for r in roads:
            if r.t.size != N or abs(r.dt - h) > 1e-12 * h:
                raise ValueError("all roads of a batch must share one time grid")
        C = np.column_stack([np.r_[p.to_vector(), t, h] for p, t in zip(params, th)])
        steps = self.stepper.n_steps
        n_chunks = -(-N // steps)
        pad = n_chunks * steps - N
        shared = len({id(r) for r in roads}) == 1 and len(set(tx)) == 1 and len(set(ty)) == 1
        blocks = []
        for r, a, b in (zip(roads[:1], tx[:1], ty[:1]) if shared else zip(roads, tx, ty)):
            D = np.vstack([disturbance_matrix(r, a, b), np.ones((1, N))])
            D = np.pad(D, ((0, 0), (0, pad)), mode="edge")
            D[-1, N:] = 0.0  # padded steps are integrated but weigh nothing
            blocks.append(D)
        return self._integrate(blocks, C, n_chunks)

    def _integrate(self, blocks: list[np.ndarray], C: np.ndarray, n_chunks: int) -> CostBatch:
        n = C.shape[1]
        k = self.stepper.n_signals
        # C-ordered (steps, rows) arrays are CasADi's column-major (rows, steps)
        Ds = [np.ascontiguousarray(B.T) for B in blocks]
        Cs = [np.ascontiguousarray(C[:, i]) for i in range(n)]

        def one(i: int) -> tuple[np.ndarray, bool]:
            return self._run_one(Ds[0] if len(Ds) == 1 else Ds[i], Cs[i], n_chunks)

        if self.workers == 1 or n == 1:
            out = [one(i) for i in range(n)]
        else:
            # buffered CasADi calls release the GIL: plain threads run in parallel
            with ThreadPoolExecutor(max_workers=min(self.workers, n)) as pool:
                out = list(pool.map(one, range(n)))
        acc = np.array([o[0] for o in out])
        diverged = np.array([o[1] for o in out], bool)
        ise, peak = acc[:, :k].copy(), acc[:, k:2 * k].copy()
        ratio = acc[:, 2 * k].copy()
        over = ratio > 1.0
        ise[diverged | over] = np.inf
        return CostBatch(ise=ise, peak=peak, pressure_ratio=ratio,
                         saturated_steps=acc[:, 2 * k + 1].copy(),
                         clamped_steps=acc[:, 2 * k + 2].copy(), diverged=diverged,
                         overpressure=over)

    def _run_one(self, D: np.ndarray, c: np.ndarray, n_chunks: int) -> tuple[np.ndarray, bool]:
        """Integrate one run chunk by chunk: (accumulators, diverged)."""
        nx, steps = self.plant.nx, self.stepper.n_steps
        x, x_next = np.zeros(nx), np.zeros(nx)
        acc = np.zeros(self.stepper.n_accumulators)
        a_next = np.zeros_like(acc)
        buf, evaluate = self.chunk.buffer()
        buf.set_arg(0, memoryview(x))
        buf.set_arg(1, memoryview(acc))
        buf.set_arg(3, memoryview(c))
        buf.set_res(0, memoryview(x_next))
        buf.set_res(1, memoryview(a_next))
        for j in range(n_chunks):
            buf.set_arg(2, memoryview(D[j * steps:(j + 1) * steps]))
            evaluate()
            if (not np.all(np.isfinite(x_next)) or np.any(np.abs(x_next) > self._bound)
                    or not np.all(np.isfinite(a_next))):
                return np.zeros_like(acc), True
            x[:] = x_next
            acc[:] = a_next
        return acc, False
