"""Which vector instruction sets this CPU (and its operating system) offers.

The vectorised kernel (:mod:`model.compute.simd`) is built once per instruction set,
the set's flags being part of the compile-cache key, and chosen at run time
from :func:`vector_isas`; without any, batches run on the scalar kernel.
"""

from __future__ import annotations

import platform
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

__all__ = ["VectorISA", "ISAS", "cpu_flags", "vector_isas", "best_isa", "isa_by_name"]


@dataclass(frozen=True)
class VectorISA:
    """A vector instruction set the kernel can be built for.

    Attributes
    ----------
    name : str
        ``"avx512"`` or ``"avx2"``.
    lanes : int
        Doubles per vector (8 or 4).
    flags : tuple of str
        gcc flags enabling it (added to the scalar kernel's flags).
    cpu_flags : tuple of str
        ``/proc/cpuinfo`` flags the CPU must report.
    """

    name: str
    lanes: int
    flags: tuple[str, ...]
    cpu_flags: tuple[str, ...]


ISAS = (VectorISA("avx512", 8, ("-mavx512f",), ("avx512f",)),
        VectorISA("avx2", 4, ("-mavx2",), ("avx2",)))
"""The instruction sets, widest first."""


@lru_cache(maxsize=1)
def cpu_flags() -> frozenset[str]:
    """Feature flags of this CPU as the Linux kernel reports them (empty elsewhere).

    The kernel lists ``avx512f`` only when it also saves the AVX-512 state,
    so a listed set is usable by processes.

    Returns
    -------
    frozenset of str
        The flags of ``/proc/cpuinfo`` (``"avx2"``, ``"fma"``, ``"avx512f"``...).
    """
    if platform.system() != "Linux":
        return frozenset()
    try:
        text = Path("/proc/cpuinfo").read_text(errors="replace")
    except OSError:
        return frozenset()
    for line in text.splitlines():
        if line.startswith("flags"):
            return frozenset(line.partition(":")[2].split())
    return frozenset()


def vector_isas(flags: frozenset[str] | None = None) -> tuple[VectorISA, ...]:
    """The instruction sets of :data:`ISAS` this CPU has, widest first.

    Parameters
    ----------
    flags : frozenset of str, optional
        CPU feature flags (default :func:`cpu_flags`).

    Returns
    -------
    tuple of VectorISA
        Those whose flags are all in ``flags``.
    """
    flags = cpu_flags() if flags is None else flags
    return tuple(i for i in ISAS if set(i.cpu_flags) <= flags)


def best_isa(flags: frozenset[str] | None = None) -> VectorISA | None:
    """The widest instruction set this CPU has.

    Parameters
    ----------
    flags : frozenset of str, optional
        CPU feature flags (default :func:`cpu_flags`).

    Returns
    -------
    VectorISA or None
        The first of :func:`vector_isas`, or ``None`` (scalar kernel only).
    """
    found = vector_isas(flags)
    return found[0] if found else None


def isa_by_name(name: str) -> VectorISA:
    """The :class:`VectorISA` called ``name``.

    Parameters
    ----------
    name : str
        ``"avx512"`` or ``"avx2"``.

    Returns
    -------
    VectorISA
        The instruction set of :data:`ISAS` of that name.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    for isa in ISAS:
        if isa.name == name:
            return isa
    raise ValueError(f"unknown instruction set {name!r}: one of "
                     f"{', '.join(i.name for i in ISAS)}")
