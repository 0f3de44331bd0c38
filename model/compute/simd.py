"""Lane kernels: one compiled call advances L cost runs in lock-step.

The C comes from :func:`model.compute.kernel_source.kernel_source` (CasADi's cost
step for a GCC vector of L doubles, lane by lane the scalar arithmetic). It
is compiled through the checked compile cache of :mod:`model.compute.compiled`
with the instruction set's flags added (so a build per instruction set,
each with its size and SHA-256 record), and loaded with :mod:`ctypes`, whose
calls release the GIL. L = 1 is the scalar twin, used as the scalar kernel
when the arithmetic differs from CasADi's own (``sine="polynomial"``,
``reciprocals=True``).
"""

from __future__ import annotations

import ctypes
import warnings
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from model.compute.compiled import (CompileOptions, CompilerWarning, compile_source,
                                    library_problem, source_library_path)
from model.compute.cpu import VectorISA
from model.integrator import CostStepper
from model.compute.kernel_source import KernelArithmetic, KernelUnavailable, kernel_source

__all__ = ["KernelUnavailable", "LaneKernel", "aligned_zeros", "arithmetic_of", "plan_groups",
           "NARROW_COST", "lane_build", "prebuild"]

_ALIGN = 64
"""Byte alignment of the arrays :func:`aligned_zeros` makes (one AVX-512 vector)."""


def arithmetic_of(options: CompileOptions) -> KernelArithmetic:
    """The kernel arithmetic chosen by compile options.

    Parameters
    ----------
    options : CompileOptions
        The options; ``sine`` and ``reciprocals`` are read.

    Returns
    -------
    KernelArithmetic
        The same choices for the lane kernel.
    """
    return KernelArithmetic(sine=options.sine, reciprocals=options.reciprocals)


def aligned_zeros(shape: tuple[int, ...]) -> np.ndarray:
    """A C-ordered float64 array of zeros whose data start on a 64-byte boundary.

    Parameters
    ----------
    shape : tuple of int
        The array's shape.

    Returns
    -------
    ndarray
        The zeros, a view into a slightly larger buffer.
    """
    n = int(np.prod(shape))
    raw = np.zeros(n + _ALIGN // 8, dtype=np.float64)
    start = (-raw.ctypes.data % _ALIGN) // 8
    return raw[start:start + n].reshape(shape)


def lane_build(stepper: CostStepper, isa: VectorISA | None,
               options: CompileOptions) -> tuple[str, str, tuple[str, ...]]:
    """Library name stem, C source and compiler flags of a lane kernel.

    Parameters
    ----------
    stepper : CostStepper
        The cost step (:func:`model.integrator.make_cost_stepper`).
    isa : VectorISA or None
        Instruction set; ``None`` for the scalar twin.
    options : CompileOptions
        Compiler, flags, cache and arithmetic.

    Returns
    -------
    name : str
        ``{step name}_{isa}`` (``_scalar`` without one).
    source : str
        The kernel's C (:func:`model.compute.kernel_source.kernel_source`).
    flags : tuple of str
        ``options.flags`` and the instruction set's flags.

    Raises
    ------
    KernelUnavailable
        When the step's source is not lane-wise.
    """
    tag = isa.name if isa is not None else "scalar"
    lanes = isa.lanes if isa is not None else 1
    flags = options.flags + (isa.flags if isa is not None else ())
    return (f"{stepper.step.name()}_{tag}", kernel_source(stepper.step, lanes,
                                                          arithmetic_of(options)), flags)


def prebuild(stepper: CostStepper, isas: list[VectorISA], options: CompileOptions) -> None:
    """Compile the lane kernels missing from the cache side by side (one gcc per core).

    Only speeds up a cold cache: whatever fails here, or is damaged, is left
    to :class:`LaneKernel`, which checks, rebuilds and warns as usual (the
    warnings of this pass are dropped).

    Parameters
    ----------
    stepper : CostStepper
        The cost step (:func:`model.integrator.make_cost_stepper`).
    isas : list of VectorISA
        The instruction sets to build.
    options : CompileOptions
        Compiler, flags, cache and arithmetic.
    """
    try:
        jobs = [lane_build(stepper, isa, options) for isa in isas]
    except KernelUnavailable:
        return  # LaneKernel says why
    jobs = [j for j in jobs if library_problem(source_library_path(*j[:2], options,
                                                                   j[2])) == "missing"]
    if len(jobs) < 2:
        return

    def build(job: tuple[str, str, tuple[str, ...]]) -> None:
        try:
            compile_source(job[0], job[1], options, flags=job[2])
        except Exception:  # noqa: BLE001  (reported by LaneKernel's own attempt)
            pass

    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        with ThreadPoolExecutor(max_workers=len(jobs)) as pool:
            list(pool.map(build, jobs))


class LaneKernel:
    """The compiled lane kernel of a :class:`~model.integrator.CostStepper`.

    Parameters
    ----------
    stepper : CostStepper
        The cost step to run lane-wise (:func:`model.integrator.make_cost_stepper`).
    isa : VectorISA or None
        Instruction set (its flags are added to ``options.flags`` and so to
        the compile-cache key); ``None`` builds the scalar twin (L = 1).
    options : CompileOptions, optional
        Compiler, cache, flags and arithmetic (``sine``, ``reciprocals``).

    Raises
    ------
    KernelUnavailable
        When the source is not lane-wise, or the library cannot be built or
        loaded (the compile cache has then warned once).
    """

    def __init__(self, stepper: CostStepper, isa: VectorISA | None,
                 options: CompileOptions | None = None) -> None:
        options = options or CompileOptions()
        self.isa = isa
        self.lanes = isa.lanes if isa is not None else 1
        step = stepper.step
        self.nx, self.na, self.nd, self.nc = (int(step.nnz_in(i)) for i in range(4))
        name, source, flags = lane_build(stepper, isa, options)
        tag = isa.name if isa is not None else "scalar"
        lib = compile_source(name, source, options, flags=flags)
        if lib is None:
            raise KernelUnavailable(f"the {tag} lane kernel could not be compiled")
        try:
            self._library = ctypes.CDLL(str(lib))  # kept: the handle owns the code
            fn = getattr(self._library, f"{step.name()}_lanes")
        except (OSError, AttributeError) as exc:
            warnings.warn(f"compiled library {lib} does not load ({exc})", CompilerWarning,
                          stacklevel=2)
            raise KernelUnavailable(str(exc)) from exc
        ptr = ctypes.POINTER(ctypes.c_double)
        fn.argtypes = [ptr] * 6 + [ctypes.c_longlong, ctypes.c_int]
        fn.restype = ctypes.c_int
        self._fn = fn
        self.library = lib

    def advance(self, x: np.ndarray, a: np.ndarray, D: np.ndarray, c: np.ndarray,
                x_out: np.ndarray, a_out: np.ndarray) -> None:
        """Advance L runs over the steps of ``D`` (the GIL is released meanwhile).

        Parameters
        ----------
        x, a : ndarray, shape (nx, L), (na, L)
            States and accumulators at the start.
        D : ndarray, shape (n_steps, nd, L) or (n_steps, nd)
            Disturbances and weights of each step, of each lane or shared
            by all lanes.
        c : ndarray, shape (nc, L)
            Constants ``[p; theta; h]`` of each lane.
        x_out, a_out : ndarray
            Receive the states and accumulators at the end.

        All arrays are C-ordered float64 aligned to one vector (8 L bytes;
        :func:`aligned_zeros` aligns to 64); this is checked.
        """
        L = self.lanes
        for name, arr, rows in (("x", x, self.nx), ("a", a, self.na), ("c", c, self.nc),
                                ("x_out", x_out, self.nx), ("a_out", a_out, self.na)):
            _check(name, arr, (rows, L), 8 * L)
        shared = D.ndim == 2
        if D.shape[1:] != ((self.nd,) if shared else (self.nd, L)):
            raise ValueError(f"D must have shape (n, {self.nd}, {L}) or (n, {self.nd}), "
                             f"got {D.shape}")
        _check("D", D, D.shape, 8 if shared else 8 * L)
        p = ctypes.POINTER(ctypes.c_double)
        self._fn(x.ctypes.data_as(p), a.ctypes.data_as(p), D.ctypes.data_as(p),
                 c.ctypes.data_as(p), x_out.ctypes.data_as(p), a_out.ctypes.data_as(p),
                 D.shape[0], int(shared))


def _check(name: str, arr: np.ndarray, shape: tuple[int, ...], align: int) -> None:
    if arr.shape != shape or arr.dtype != np.float64 or not arr.flags.c_contiguous:
        raise ValueError(f"{name} must be a C-ordered float64 array of shape {shape}")
    if arr.ctypes.data % align:
        raise ValueError(f"{name} must start on a {align}-byte boundary (aligned_zeros)")


NARROW_COST = 0.55
"""Time of one call of the narrower kernel (AVX2, 4 lanes) over one of the wider
(AVX-512, 8 lanes), measured by bench/bench_kernel.py (0.5 to 0.6): the
divisions and square roots cost the same per lane in both."""


def plan_groups(n: int, lanes: tuple[int, ...], cost: tuple[float, ...],
                workers: int) -> list[tuple[int, int, int]]:
    """Split ``n`` runs into kernel calls for the shortest wall time on ``workers`` threads.

    Parameters
    ----------
    n : int
        Runs in the batch.
    lanes : tuple of int
        Lanes of each available kernel, widest first (one or two kernels).
    cost : tuple of float
        Relative time of one call of each kernel.
    workers : int
        Threads taking the calls longest first, each the next when it is free.

    Returns
    -------
    list of (kernel index, first run, runs)
        Calls covering runs ``0 .. n-1`` in order, the costliest first. With
        two kernels, some wide calls are traded for narrow ones when that
        shortens the estimated wall time (20 runs: 8 + 8 + 4 instead of
        8 + 8 + 8 with 4 padding lanes).
    """
    wide = lanes[0]
    best = None
    for k in range(-(-n // wide), -1, -1):
        rest = max(0, n - k * wide)
        if rest and len(lanes) == 1:
            continue
        m = -(-rest // lanes[1]) if rest else 0
        costs = [cost[0]] * k + ([cost[1]] * m if m else [])
        finish = [0.0] * max(1, workers)
        for c in costs:  # longest first onto the first free thread
            i = finish.index(min(finish))
            finish[i] += c
        key = (round(max(finish), 9), round(sum(costs), 9))
        if best is None or key < best[0]:
            best = (key, k, m)
    _, k, m = best
    calls, start = [], 0
    for _ in range(k):
        calls.append((0, start, min(wide, n - start)))
        start += wide
    for _ in range(m):
        calls.append((1, start, min(lanes[1], n - start)))
        start += lanes[1]
    return calls
