"""Command-line options choosing the batch kernel, shared by every command that runs batches.

``--kernel auto|simd|scalar`` picks the kernel of
:class:`model.compute.batch.BatchCostRunner` (the results are the same to the last
bit); ``--arithmetic exact|fast`` picks the arithmetic (``fast``: the
polynomial sine and reciprocals of run constants, a last-bit change of the
model, off by default). A command adds them with :func:`add_kernel_argument`
and turns them into compile options with :func:`kernel_compile_options`.
"""

from __future__ import annotations

import argparse
import dataclasses

from model.compute.compiled import KERNELS, CompileOptions
from model.workbench.errors import SettingError

__all__ = ["add_kernel_argument", "kernel_compile_options", "ARITHMETICS"]

ARITHMETICS = ("exact", "fast")
"""Choices of ``--arithmetic``."""


def add_kernel_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup,
                        arithmetic: bool = True) -> None:
    """Add ``--kernel`` (and, unless ``arithmetic`` is false, ``--arithmetic``) to a parser.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the options go.
    arithmetic : bool
        Whether to add ``--arithmetic`` too.
    """
    parser.add_argument("--kernel", choices=KERNELS, default="auto",
                        help="batch kernel: 'simd' runs 4 or 8 simulations per call with AVX2 or "
                             "AVX-512 (same results to the last bit as 'scalar'); 'auto' uses it "
                             "when the CPU has it")
    if arithmetic:
        parser.add_argument("--arithmetic", choices=ARITHMETICS, default="exact",
                            help="'fast': friction sine as a polynomial and divisions by "
                                 "parameters as multiplications by reciprocals, in both kernels "
                                 "(costs change in their last digits; about 1.5-2x faster)")


def kernel_compile_options(args: argparse.Namespace,
                           base: CompileOptions | None = None) -> CompileOptions:
    """Compile options with the kernel and arithmetic of parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace
        From a parser given :func:`add_kernel_argument`; a missing option
        keeps ``base``'s value.
    base : CompileOptions, optional
        The options to change (default :class:`CompileOptions`).

    Returns
    -------
    CompileOptions
        ``base`` with ``kernel``, ``sine`` and ``reciprocals`` from the arguments.

    Raises
    ------
    ValueError
        For an ``arithmetic`` not in :data:`ARITHMETICS`.
    """
    base = base or CompileOptions()
    changes: dict[str, object] = {}
    if getattr(args, "kernel", None) is not None:
        changes["kernel"] = args.kernel
    arithmetic = getattr(args, "arithmetic", None)
    if arithmetic is not None:
        if arithmetic not in ARITHMETICS:
            raise SettingError(f"arithmetic must be one of {', '.join(ARITHMETICS)}, "
                               f"got {arithmetic!r}", "arithmetic")
        fast = arithmetic == "fast"
        changes["sine"] = "polynomial" if fast else "libm"
        changes["reciprocals"] = fast
    return dataclasses.replace(base, **changes)
