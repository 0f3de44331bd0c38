"""Command-line options shared by the analysis commands (compare, sweeps, report).

Options that every command of the project uses (``--out``, ``--quiet``,
``--workers``, the vehicle's ``--set/--config``, plant options) are in
:mod:`model.workbench.cli`; this module adds the ones about the vehicles compared.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from model.workbench.cli import ArgumentParser
from model.workbench.errors import SettingError, prefixed
from model.controllers.lqr import DEFAULT_FORCE_BOUND

if TYPE_CHECKING:
    from tuning.results import AbcResult, LqrResult

__all__ = ["command_parser", "add_abc_argument", "add_contenders_argument", "add_cache_arguments",
           "CONTENDER_KINDS", "parse_contenders", "check_abc_file", "read_abc_file",
           "check_config_file", "require_not_empty", "ABC_MAX_BYTES", "DEFAULT_FORCE_BOUND",
           "add_lqr_argument", "add_force_bound_argument", "force_bound_from_args",
           "read_lqr_file"]

CONTENDER_KINDS = ("passive", "abcf", "lqr")
"""The vehicles an analysis can compare, in the order they are listed."""


def command_parser(module: str, description: str) -> argparse.ArgumentParser:
    """The parser of ``python -m <module>``, showing every option's default in ``--help``.

    A :class:`model.workbench.cli.ArgumentParser`: negative numbers in any
    notation (``-1e6``) are read as values, and a bad option is one line
    ``error: --x: ... (expected ...)`` with exit status 2.

    Parameters
    ----------
    module : str
        The module run by ``python -m`` (the program name shown).
    description : str
        The text of ``--help`` above the options.

    Returns
    -------
    argparse.ArgumentParser
        The parser, without options yet.
    """
    return ArgumentParser(prog=f"python -m {module}", description=description,
                          formatter_class=argparse.ArgumentDefaultsHelpFormatter)


def require_not_empty(args: argparse.Namespace, *options: str) -> None:
    """Refuse an option given as an empty string (``--out ''`` would mean the working folder).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.
    *options : str
        The options to check, as spelled on the command line (``--out``).

    Raises
    ------
    ValueError
        ``--out must not be empty``.
    """
    for option in options:
        value = getattr(args, option.lstrip("-").replace("-", "_"))
        if value is not None and not str(value).strip():
            raise ValueError(f"{option} must not be empty")


def check_config_file(path: str | None) -> None:
    """Refuse a ``--config`` that is a device or a pipe before it is opened.

    :func:`model.overrides.load_toml` caps what it reads and names the file
    for a folder, a missing, large or non-UTF-8 file, but opening a FIFO
    waits for a writer for ever; this refuses it at once, as the sweeps do.

    Parameters
    ----------
    path : str or None
        The ``--config`` value; None: nothing to check.

    Raises
    ------
    ValueError
        ``--config F is not a regular file (a device or a pipe?) ...``.
    """
    if path is None:
        return
    p = Path(path)
    if p.exists() and not p.is_dir() and not p.is_file():
        raise ValueError(f"--config {path} is not a regular file (a device or a pipe?); "
                         "expected a TOML file")


ABC_MAX_BYTES = 64 << 20
"""Largest ``--abc`` file read [bytes] (64 MiB; a result is a few hundred KiB)."""


def check_abc_file(path: str | Path | None, option: str = "abc") -> Path | None:
    """Refuse an ``--abc`` that cannot be an ``abc_result.json``, before it is read.

    The same checks and messages as the sweeps
    (:func:`analysis.sweeps.contenders.contender_specs`): a folder, a device or
    pipe (``/dev/zero`` would be read until the memory runs out), a file over
    :data:`ABC_MAX_BYTES`. A missing file is left to
    :func:`tuning.results.read_result`, which says so.

    Parameters
    ----------
    path : path or None
        The file given; None: no file.
    option : str
        The setting named in the messages (``abc``, ``lqr_file`` of
        :func:`analysis.comparison.lineup.default_contenders`; a command names
        its flag, ``--abc``, ``--lqr``: :func:`model.workbench.cli.flags_in_errors`).

    Returns
    -------
    Path or None
        ``path``, or None when no file was given.

    Raises
    ------
    ValueError
        One line naming the option and the file.
    """
    if path is None:
        return None
    p = Path(path)
    if not str(path).strip():
        raise SettingError(f"{option} must not be empty", option)
    if p.is_dir():
        raise SettingError(f"{option} {path} is a folder; expected an abc_result.json file",
                           option)
    if p.exists() and not p.is_file():
        raise SettingError(f"{option} {path} is not a regular file (a device or a pipe?); "
                           "expected an abc_result.json file", option)
    if p.exists() and p.stat().st_size > ABC_MAX_BYTES:
        raise SettingError(f"{option} {path} is {p.stat().st_size} bytes; an abc_result.json "
                           f"is at most {ABC_MAX_BYTES} bytes", option)
    return p


def add_abc_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup,
                     help: str = "abc_result.json of python -m tuning.abc (default: the paper's "
                                 "Table 3)") -> None:
    """Add ``--abc FILE``: the tuned ABCF centres (:func:`tuning.results.read_result`).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option is added.
    help : str
        The option's ``--help`` text.
    """
    parser.add_argument("--abc", metavar="FILE", help=help)


def add_abc_also_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--abc-also FILE`` (repeatable): more tuned ABCF results beside ``--abc``, each a
    contender named after its folder (e.g. a composite-cost tuning, docs/tuning.md).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option is added.
    """
    parser.add_argument("--abc-also", metavar="FILE", action="append", default=[],
                        help="another abc_result.json compared beside --abc (repeatable), "
                             "e.g. a tuning with --cost/--roads; named 'ABCF (<its folder>)'")


def add_lqr_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--lqr FILE``: a tuned LQR (:func:`tuning.results.read_lqr_result`).

    With it the ``LQR`` contender uses the tuned weights and the hand-set
    Bryson LQR is shown beside it as ``LQR-Bryson``.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option is added.
    """
    parser.add_argument("--lqr", metavar="FILE",
                        help="abc_result.json of python -m tuning.abc --controller lqr: the LQR "
                             "contender uses its tuned weights, the Bryson LQR is shown beside "
                             "it as LQR-Bryson (default: the Bryson LQR alone)")


def add_force_bound_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--force-bound N`` (equal authority) and ``--no-force-bound``.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option is added.
    """
    parser.add_argument("--force-bound", type=float, default=DEFAULT_FORCE_BOUND, metavar="N",
                        help="every controller's commanded forces are clipped to +-N [N] "
                             "(equal authority; default the ABCF centre bound)")
    parser.add_argument("--no-force-bound", action="store_true",
                        help="no common bound: the LQR saturates at A_p P_s, the ABCF at its "
                             "centres")


def force_bound_from_args(args: argparse.Namespace) -> float | None:
    """The checked ``--force-bound`` [N], or None with ``--no-force-bound``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``force_bound`` [N] and, optionally,
        ``no_force_bound``.

    Returns
    -------
    float or None
        The bound [N]; None with ``--no-force-bound``.

    Raises
    ------
    ValueError
        ``--force-bound must be a positive finite force ...``.
    """
    if getattr(args, "no_force_bound", False):
        return None
    v = float(args.force_bound)
    if not (v > 0 and v < float("inf")):
        raise ValueError(f"--force-bound must be a positive finite force, got {v:g} N")
    return v


def add_contenders_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """Add ``--contenders LIST``: comma-separated vehicles among :data:`CONTENDER_KINDS`.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option is added.
    """
    parser.add_argument("--contenders", default=",".join(CONTENDER_KINDS),
                        help="comma-separated: " + ", ".join(CONTENDER_KINDS))


def parse_contenders(value: str) -> list[str]:
    """The kinds of a ``--contenders`` value: stripped, empty entries dropped.

    Parameters
    ----------
    value : str
        The ``--contenders`` value, e.g. ``"passive,abcf"``.

    Returns
    -------
    list of str
        The kinds, in the order given (not checked here).
    """
    return [c.strip() for c in value.split(",") if c.strip()]


def add_cache_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup,
                        default_help: str, no_cache_help: str = "recompute every sweep") -> None:
    """Add ``--cache DIR`` and ``--no-cache`` (the sweep cache).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option is added.
    default_help : str
        The ``--help`` text of ``--cache``.
    no_cache_help : str
        The ``--help`` text of ``--no-cache``.
    """
    parser.add_argument("--cache", metavar="DIR", help=default_help)
    parser.add_argument("--no-cache", action="store_true", help=no_cache_help)


def read_abc_file(path: str | Path, option: str = "abc") -> "AbcResult":
    """:func:`tuning.results.read_result` of an ``abc`` file, every error one line naming it.

    :func:`check_abc_file` first; then the errors of the reader that are not
    already a ``ValueError`` naming the file (a JSON value of the wrong type,
    bytes that are not UTF-8) are turned into one, as the sweeps do.

    Parameters
    ----------
    path : str or Path
        The ``abc_result.json`` of the tuned ABCF centres.
    option : str
        The setting named in the messages (:func:`check_abc_file`).

    Returns
    -------
    tuning.results.AbcResult

    Raises
    ------
    ValueError
        ``abc FILE cannot be read as an abc_result.json: ...``, a tuned LQR
        result (``pass it with lqr_file``) and the reader's own messages
        (which name the file).
    """
    from tuning.results import tuned_controller

    result = _read_tuned(path, option)
    if tuned_controller(result) != "abcf":
        raise SettingError(f"{path} is a tuned LQR result (\"controller\": \"lqr\"), not ABCF "
                           "centres: pass it with lqr_file", "lqr_file")
    return result


def read_lqr_file(path: str | Path, option: str = "lqr_file") -> "LqrResult":
    """:func:`tuning.results.read_lqr_result` of an ``lqr_file``, every error one line.

    The checks of :func:`check_abc_file` (naming ``option``) first.

    Parameters
    ----------
    path : str or Path
        The ``abc_result.json`` of a tuned LQR.
    option : str
        The setting named in the messages (:func:`check_abc_file`).

    Returns
    -------
    tuning.results.LqrResult
        What :func:`tuning.results.read_lqr_result` reads from the file.

    Raises
    ------
    ValueError
        As :func:`read_abc_file`; an ABCF result (``pass it with abc``).
    """
    from tuning.results import tuned_controller

    result = _read_tuned(path, option)
    if tuned_controller(result) != "lqr":
        raise SettingError(f"{path} holds ABCF centres, not a tuned LQR (no \"controller\": "
                           "\"lqr\"): pass it with abc, or tune the LQR (python -m tuning.abc "
                           "--controller lqr)", "abc")
    return result


def _read_tuned(path: str | Path, option: str) -> "AbcResult | LqrResult":
    """:func:`tuning.results.read_tuned_result`, every error one line naming ``option``."""
    from tuning.results import read_tuned_result

    check_abc_file(path, option)
    try:
        return read_tuned_result(path)
    except (OSError, UnicodeDecodeError, TypeError, AttributeError, KeyError,
            IndexError) as exc:
        why = getattr(exc, "strerror", None) or f"{type(exc).__name__}: {exc}"
        raise SettingError(f"{option} {path} cannot be read as an abc_result.json: {why}",
                           option) from None
    except ValueError as exc:
        if str(path) in str(exc):
            raise
        raise prefixed(exc, f"{option} {path}: ", option) from None
