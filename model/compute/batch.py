"""Integral costs of many runs at once, on several threads.

:class:`BatchCostRunner` compiles one :func:`model.integrator.make_cost_stepper`
chunk and evaluates a batch of runs (different roads, torques, parameter
sets or controller parameters) on a pool of threads: each run calls the
compiled chunk through CasADi's zero-copy ``Function.buffer()`` API, which
releases the GIL while the C code runs, and no trajectory is stored.
Converting inputs to ``DM`` for an ordinary call cost more than the
integration itself, and CasADi's ``map('thread')`` scaled worse
(docs/performance.md). A run that diverges stops early. Every run starts from
its own initial state (``x0``, default the zero state; the sweeps start each
contender at rest, docs/sweeps.md) and reports its final state.
Runs that diverge are flagged (rejected), never raised; the physical limits
(relief valve, stops, lift-off; docs/model.md, limits) are counted, not rejected.

With the vectorised kernel (:mod:`model.compute.simd`, ``kernel="auto"`` on a CPU
with AVX2 or AVX-512) one call advances L runs (4 or 8) in lock-step; a
batch is padded to whole vectors (the padding lanes repeat the last run and
are dropped), its rest may go to the narrower kernel (AVX2 beside AVX-512,
:func:`model.compute.simd.plan_groups`), and the calls share the thread pool. Costs,
peaks and flags equal the scalar kernel's to the last bit.
"""

from __future__ import annotations

import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Sequence

import casadi as ca
import numpy as np

from model.compute.compiled import KERNELS, CompileOptions, CompilerWarning, compile_function
from model.compute.cpu import VectorISA, best_isa, vector_isas
from model.dynamics import Plant
from model.integrator import ACCUMULATOR_FLAGS, CHUNK_STEPS, Controller, make_cost_stepper
from model.laws import as_controller
from model.parameters import Parameters
from model.roads.profile import RoadProfile
from model.compute.simd import (NARROW_COST, KernelUnavailable, LaneKernel, aligned_zeros,
                                arithmetic_of, plan_groups, prebuild)
from model.simulation import disturbance_matrix, divergence_bounds
from model.workbench.validation import require_int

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
    relief_steps : ndarray, shape (n,)
        Steps with any relief valve open (0 for a passive plant).
    stop_steps : ndarray, shape (n,)
        Steps with any suspension (corner or seat) on a bump or rebound stop.
    airborne_steps : ndarray, shape (n,)
        Steps with any wheel off the road.
    diverged : ndarray of bool, shape (n,)
        Non-finite or runaway state: the only rejection.
    final_state : ndarray, shape (n, nx), optional
        State at the end of the last chunk (after the padded steps; pressures
        in MPa); ``nan`` for a rejected run.
    """

    ise: np.ndarray
    peak: np.ndarray
    pressure_ratio: np.ndarray
    saturated_steps: np.ndarray
    clamped_steps: np.ndarray
    diverged: np.ndarray
    relief_steps: np.ndarray | None = None
    stop_steps: np.ndarray | None = None
    airborne_steps: np.ndarray | None = None
    final_state: np.ndarray | None = None

    def __post_init__(self) -> None:
        zeros = np.zeros(np.shape(self.diverged))
        for name in ("relief_steps", "stop_steps", "airborne_steps"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, zeros.copy())

    @property
    def rejected(self) -> np.ndarray:
        """Diverged runs (their ISE is inf)."""
        return np.asarray(self.diverged, bool)

    @property
    def overpressure(self) -> np.ndarray:
        """``|P_L| > P_s`` at some step: informative only (the relief valve, if on,
        limits it; such a run is kept, not rejected)."""
        return np.asarray(self.pressure_ratio) > 1.0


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
        The plant (:func:`model.dynamics.build_plant`).
    signals : casadi.Function
        ``(m) -> s``: the signals whose squares are integrated.
    controller : Controller, casadi.Function, control.LTI or callable, optional
        Feedback law on the measurements (other forms than a :class:`Controller` through
        :func:`model.laws.as_controller`); without it the inputs are zero.
    workers : int
        Threads for a batch.
    compile : CompileOptions, optional
        Compiler, cache, kernel and arithmetic (default :class:`CompileOptions`).
    chunk_steps : int
        Steps per compiled chunk.
    name : str
        Prefix of the generated function names.
    kernel : {"auto", "simd", "scalar"}, optional
        Overrides ``compile.kernel`` (:class:`model.compute.compiled.CompileOptions`):
        ``"simd"`` requires AVX2 or AVX-512 (``ValueError`` otherwise),
        ``"auto"`` uses it when the CPU has it. A vectorised build that fails
        warns once and the scalar kernel is used.
    isa : VectorISA, optional
        Instruction set of the vectorised kernel (default: the widest this
        CPU has, :func:`model.compute.cpu.best_isa`).
    narrow : bool
        Also build the next narrower instruction set's kernel (AVX2 beside
        AVX-512) for the rest of a batch (:func:`model.compute.simd.plan_groups`).

    Attributes
    ----------
    kernel : str
        The kernel in use, ``"simd"`` or ``"scalar"``.
    lanes : int
        Runs per kernel call (1 for the scalar kernel).
    """

    def __init__(self, plant: Plant, signals: ca.Function, controller: Any = None,
                 workers: int = DEFAULT_WORKERS, compile: CompileOptions | None = None,
                 chunk_steps: int = CHUNK_STEPS, name: str = "batch_cost",
                 kernel: str | None = None, isa: VectorISA | None = None,
                 narrow: bool = True) -> None:
        workers = require_int("workers", workers, 1)
        self.plant = plant
        if controller is not None:
            controller = as_controller(controller, plant)
        self.controller: Controller | None = controller
        self.workers = workers
        self._compile = compile or CompileOptions()
        kernel = self._compile.kernel if kernel is None else kernel
        if kernel not in KERNELS:
            raise ValueError(f"kernel must be one of {', '.join(KERNELS)}, got {kernel!r}")
        self.stepper = make_cost_stepper(plant, signals, controller, n_steps=chunk_steps,
                                         name=name)
        self._bound = divergence_bounds(plant.nx)
        self._vector: LaneKernel | None = None
        self._narrow: LaneKernel | None = None
        if isa is not None and isa not in vector_isas():
            raise ValueError(f"this CPU has no {isa.name.upper()} (its vector sets: "
                             f"{', '.join(i.name for i in vector_isas()) or 'none'})")
        isa = isa or best_isa()
        if kernel == "simd" and isa is None:
            raise ValueError("kernel 'simd' needs a CPU with AVX2 or AVX-512; this one has "
                             "neither (use 'auto' or 'scalar')")
        exact = arithmetic_of(self._compile).exact
        if not self._compile.enabled and not exact:
            raise ValueError("sine='polynomial' and reciprocals=True need compiled kernels")
        if kernel != "scalar" and isa is not None and self._compile.enabled:
            narrower = [i for i in vector_isas() if i.lanes < isa.lanes]
            prebuild(self.stepper, [isa] + narrower[:1 if narrow else 0], self._compile)
            self._vector = self._build_vector(isa)
            if self._vector is not None and narrower and narrow:
                self._narrow = self._build_narrow(narrower[0])
        if self._vector is None and not exact:
            # CasADi's chunk cannot compute the changed arithmetic: the scalar twin can
            self._vector = LaneKernel(self.stepper, None, self._compile)
        self.kernel = "simd" if self._vector is not None and self._vector.lanes > 1 else "scalar"
        self.lanes = self._vector.lanes if self._vector is not None else 1
        if self._vector is None:
            self.chunk  # noqa: B018  (build the scalar chunk now, not in the first batch)

    def _build_narrow(self, isa: VectorISA) -> LaneKernel | None:
        """The narrower kernel for the rest of a batch, or ``None`` (silently: the wide works)."""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", CompilerWarning)
            try:
                kernel = LaneKernel(self.stepper, isa, self._compile)
            except KernelUnavailable:
                return None
        for w in caught:  # a damaged library rebuilt: say it
            warnings.warn(str(w.message), w.category, stacklevel=3)
        return kernel

    def _build_vector(self, isa: VectorISA) -> LaneKernel | None:
        """The vectorised kernel, or ``None``; at most one warning either way.

        A failed vector build is reported once: as such when the scalar
        kernel compiles, else by the scalar kernel's own fallback warning.
        """
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", CompilerWarning)
            try:
                kernel = LaneKernel(self.stepper, isa, self._compile)
            except KernelUnavailable as exc:
                kernel, why = None, str(exc)
        others = [w for w in caught if not issubclass(w.category, CompilerWarning)]
        for w in others:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        ours = [w for w in caught if issubclass(w.category, CompilerWarning)]
        if kernel is not None:
            for w in ours:  # a damaged library rebuilt: say it
                warnings.warn(str(w.message), CompilerWarning, stacklevel=3)
            return kernel
        with warnings.catch_warnings(record=True) as scalar_caught:
            warnings.simplefilter("always", CompilerWarning)
            self.chunk  # noqa: B018
        if scalar_caught:  # the scalar kernel's own fallback says it all
            for w in scalar_caught:
                warnings.warn(str(w.message), w.category, stacklevel=3)
        else:
            detail = str(ours[-1].message) if ours else why
            warnings.warn(f"vectorised {isa.name} kernel unavailable ({detail}): using the "
                          "scalar kernel", CompilerWarning, stacklevel=3)
        return None

    @cached_property
    def chunk(self) -> ca.Function:
        """The scalar kernel: the compiled cost chunk (built on first use with ``"simd"``)."""
        return compile_function(self.stepper.chunk, self._compile)

    def run(self, roads: RoadProfile | Sequence[RoadProfile],
            parameters: Parameters | Sequence[Parameters] | None = None,
            theta: np.ndarray | None = None, torque_x: float | Sequence[float] = 0.0,
            torque_y: float | Sequence[float] = 0.0,
            x0: np.ndarray | None = None) -> CostBatch:
        """Evaluate a batch of runs; every argument is one value or one per run.

        Parameters
        ----------
        roads : RoadProfile or sequence
            All on the same time grid.
        parameters : Parameters or sequence, optional
            Plant parameters, one set for all runs or one per run (default: the paper's).
        theta : ndarray, shape (n_theta,) or (n, n_theta), optional
            Controller parameters (default: the controller's own).
        torque_x, torque_y : float or sequence of float
            Constant roll and pitch torques [N m].
        x0 : ndarray, shape (nx,) or (n, nx), optional
            Initial state of each run (pressures in MPa, as
            :func:`analysis.contenders.rest_state` gives it); default the
            zero state. Both kernels start every lane from it.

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
        X0 = self._initial_states(x0, n)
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
        return self._integrate(blocks, C, n_chunks, X0)

    def _initial_states(self, x0: np.ndarray | None, n: int) -> np.ndarray:
        """Initial states, shape (nx, n) (zeros without ``x0``)."""
        nx = self.plant.nx
        if x0 is None:
            return np.zeros((nx, n))
        X = np.asarray(x0, float)
        X = X.reshape(1, -1) if X.ndim == 1 else X
        if X.ndim != 2 or X.shape[1] != nx:
            raise ValueError(f"x0 must have {nx} entries per run, got shape {np.shape(x0)}")
        if not np.all(np.isfinite(X)):
            raise ValueError("x0 must be finite")
        return np.asarray(_broadcast("x0", list(X), n)).T.copy()

    def _integrate(self, blocks: list[np.ndarray], C: np.ndarray, n_chunks: int,
                   X0: np.ndarray) -> CostBatch:
        if self._vector is not None:
            acc, diverged, xf = self._integrate_vector(blocks, C, n_chunks, X0)
        else:
            acc, diverged, xf = self._integrate_scalar(blocks, C, n_chunks, X0)
        xf[diverged] = np.nan
        k = self.stepper.n_signals
        ise, peak = acc[:, :k].copy(), acc[:, k:2 * k].copy()
        ratio = acc[:, 2 * k].copy()
        ise[diverged] = np.inf
        flags = {f: acc[:, 2 * k + 1 + j].copy() for j, f in enumerate(ACCUMULATOR_FLAGS)}
        return CostBatch(ise=ise, peak=peak, pressure_ratio=ratio,
                         saturated_steps=flags["valve_saturated"],
                         clamped_steps=flags["sqrt_clamped"], diverged=diverged,
                         relief_steps=flags["relief_active"], stop_steps=flags["on_stop"],
                         airborne_steps=flags["airborne"], final_state=xf)

    def _map(self, fn, n: int) -> list:
        if self.workers == 1 or n == 1:
            return [fn(i) for i in range(n)]
        # buffered CasADi calls and ctypes calls release the GIL: threads run in parallel
        with ThreadPoolExecutor(max_workers=min(self.workers, n)) as pool:
            return list(pool.map(fn, range(n)))

    def _integrate_vector(self, blocks: list[np.ndarray], C: np.ndarray, n_chunks: int,
                          X0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = C.shape[1]
        kernels = [self._vector] + ([self._narrow] if self._narrow is not None else [])
        calls = plan_groups(n, tuple(k.lanes for k in kernels),
                            (1.0, NARROW_COST)[:len(kernels)], self.workers)
        # one road for all: (steps, rows) doubles, broadcast to the lanes in the kernel
        shared = np.ascontiguousarray(blocks[0].T) if len(blocks) == 1 else None

        def one(g: int) -> tuple[np.ndarray, np.ndarray]:
            kern, first, count = kernels[calls[g][0]], calls[g][1], calls[g][2]
            L = kern.lanes
            lane = np.minimum(first + np.arange(L), first + count - 1)  # padding repeats
            c = aligned_zeros((C.shape[0], L))
            c[:] = C[:, lane]
            if shared is not None:
                D = shared
            else:
                rows, steps = blocks[0].shape
                D = aligned_zeros((steps, rows, L))
                for i, run in enumerate(lane):
                    D[:, :, i] = blocks[run].T
            x = aligned_zeros((X0.shape[0], L))
            x[:] = X0[:, lane]
            acc, diverged, xf = self._run_group(kern, D, c, n_chunks, x)
            return acc[:, :count], diverged[:count], xf[:, :count]

        out = self._map(one, len(calls))
        acc = np.concatenate([o[0].T for o in out])
        diverged = np.concatenate([o[1] for o in out])
        xf = np.concatenate([o[2].T for o in out])
        return acc, diverged, xf

    def _run_group(self, kern: LaneKernel, D: np.ndarray, c: np.ndarray, n_chunks: int,
                   x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Integrate L runs chunk by chunk from the aligned states ``x`` (nx, L):
        (accumulators (na, L), diverged (L,), final states (nx, L))."""
        L, steps = kern.lanes, self.stepper.n_steps
        x_next = aligned_zeros((kern.nx, L))
        a, a_next = aligned_zeros((kern.na, L)), aligned_zeros((kern.na, L))
        diverged = np.zeros(L, bool)
        bound = self._bound[:, None]
        for j in range(n_chunks):
            kern.advance(x, a, D[j * steps:(j + 1) * steps], c, x_next, a_next)
            # the scalar kernel's test, lane by lane, at the same steps
            diverged |= (~np.all(np.isfinite(x_next), axis=0)
                         | np.any(np.abs(x_next) > bound, axis=0)
                         | ~np.all(np.isfinite(a_next), axis=0))
            if diverged.any():  # a diverged lane goes on harmlessly from zero, ignored
                x_next[:, diverged] = 0.0
                a_next[:, diverged] = 0.0
            x, x_next = x_next, x
            a, a_next = a_next, a
        return a, diverged, x.copy()

    def _integrate_scalar(self, blocks: list[np.ndarray], C: np.ndarray, n_chunks: int,
                          X0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = C.shape[1]
        # C-ordered (steps, rows) arrays are CasADi's column-major (rows, steps)
        Ds = [np.ascontiguousarray(B.T) for B in blocks]
        Cs = [np.ascontiguousarray(C[:, i]) for i in range(n)]

        def one(i: int) -> tuple[np.ndarray, bool, np.ndarray]:
            return self._run_one(Ds[0] if len(Ds) == 1 else Ds[i], Cs[i], n_chunks,
                                 X0[:, i])

        out = self._map(one, n)
        return (np.array([o[0] for o in out]), np.array([o[1] for o in out], bool),
                np.array([o[2] for o in out]))

    def _run_one(self, D: np.ndarray, c: np.ndarray, n_chunks: int,
                 x0: np.ndarray) -> tuple[np.ndarray, bool, np.ndarray]:
        """Integrate one run chunk by chunk from ``x0``: (accumulators, diverged, final state)."""
        nx, steps = self.plant.nx, self.stepper.n_steps
        x, x_next = np.array(x0, float), np.zeros(nx)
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
                return np.zeros_like(acc), True, np.full(nx, np.nan)
            x[:] = x_next
            acc[:] = a_next
        return acc, False, x.copy()
