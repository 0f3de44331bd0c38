"""Command-line helpers shared by the project's ``python -m`` entry points.

They only parse arguments and report errors; the work is done by library
functions that a notebook user can call directly.

One-line option errors
    :class:`ArgumentParser`, the parser of every command and of its
    sub-commands, prints a bad option as one line ``error: --option: <what is
    wrong> (expected <form>)`` and exits with status 2, without argparse's
    usage block (``--help`` prints it). The ``type`` functions here
    (:func:`positive_int`, :func:`finite_float` ...) raise
    :class:`OptionValueError`, which carries the form expected; a value a
    message repeats is cut at :data:`MAX_ECHO` characters (:func:`shorten`).

Negative numbers as option values
    argparse takes ``-1`` and ``-1.5`` for values but ``-1e6`` for an option
    (``--bounds -1e6 1e6`` is "expected 2 arguments"). :class:`ArgumentParser`
    and :func:`accept_negative_numbers` make a parser read every number,
    scientific notation and ``-inf`` included, as a value;
    :func:`model.options.add_parameter_arguments` and :func:`add_output_argument` apply it
    to the parser they are given, so every command that uses them gets it.

Signals and errors (:func:`run_main`)
    Expected errors become one line ``error: ...`` and exit code 2. Ctrl-C
    (SIGINT) prints ``interrupted`` and exits 130. SIGTERM (``kill PID``)
    raises :class:`Terminated`, a subclass of ``KeyboardInterrupt``, in the
    main thread: code that checkpoints on ``KeyboardInterrupt`` does so on
    SIGTERM as well; then ``terminated`` is printed and the exit code is 143
    (128 + 15), as for a process killed by SIGTERM. Compiler warnings
    (:class:`model.compute.compiled.CompilerWarning`) are printed as one line
    ``warning: ...``.
"""

from __future__ import annotations

import argparse
import functools
import math
import re
import sys
import warnings
from contextlib import contextmanager
from typing import Any, Callable, Iterator, Mapping, NoReturn, Sequence, Union

from model.workbench.errors import DiskFullError, RunError, SettingError
from model.workbench.signals import HeldSignals, Terminated, interrupts_raised
from model.workbench.validation import MAX_ECHO, shorten

__all__ = ["add_output_argument", "add_quiet_argument", "run_main", "ArgumentParser",
           "accept_negative_numbers", "parse_seeds", "MAX_SEEDS", "EXIT_ERROR", "EXIT_INTERRUPTED",
           "EXIT_TERMINATED", "finite_float", "positive_float", "non_negative_float",
           "non_negative_int", "positive_int", "one_line_warnings", "flag_words",
           "flags_in_errors", "OptionValueError"]

Parser = Union[argparse.ArgumentParser, "argparse._ArgumentGroup"]

EXIT_ERROR = 2
"""Exit code of bad input and expected errors."""
EXIT_INTERRUPTED = 130
"""Exit code after Ctrl-C (128 + SIGINT)."""
EXIT_TERMINATED = 143
"""Exit code after SIGTERM (128 + SIGTERM)."""

NEGATIVE_NUMBER = re.compile(r"^-(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf|infinity|nan)$",
                             re.IGNORECASE)
"""What a parser made by :class:`ArgumentParser` reads as a negative number
(``-1``, ``-1.5``, ``-.5``, ``-1e6``, ``-2.5E-3``, ``-inf``), not as an option."""


def accept_negative_numbers(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Make ``parser`` read negative numbers in scientific notation as values.

    argparse only takes ``-1`` / ``-1.5`` for values; with this, ``-1e6`` and
    ``-inf`` are values too (the latter to be refused with a clear message by
    the option's checks). A parser with an option that itself looks like a
    negative number (``-1``) is left as it is.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser to change (an argument group is left as it is).

    Returns
    -------
    argparse.ArgumentParser
        ``parser``.
    """
    if isinstance(parser, argparse.ArgumentParser) and not parser._has_negative_number_optionals:
        parser._negative_number_matcher = NEGATIVE_NUMBER
    return parser


def _shown(value: Any) -> str:
    return shorten(repr(value))


class OptionValueError(argparse.ArgumentTypeError):
    """An option's value refused by its ``type``: what is wrong and the form expected.

    :class:`ArgumentParser` prints it as ``error: --option: <problem> (expected <form>)``.

    Parameters
    ----------
    problem : str
        What is wrong with the value (``"'0' is below 1"``).
    expected : str
        The form the option takes (``"an integer >= 1"``).
    """

    def __init__(self, problem: str, expected: str) -> None:
        super().__init__(problem)
        self.problem = problem
        self.expected = expected


_BUILTIN_FORMS = {int: "an integer, such as 12", float: "a number, such as 0.5 or 1e-3"}
"""The form expected by an option of ``type=int`` or ``type=float``."""

_BUILTIN_PROBLEMS = {int: "is not an integer", float: "is not a number"}

_NARGS_PROBLEMS = {
    "expected one argument": "no value given (expected one value)",
    "expected at most one argument": "more than one value given (expected at most one value)",
    "expected at least one argument": "no value given (expected one or more values)",
}

_ARGUMENT_ERROR = re.compile(r"argument (\S+): (.*)", re.DOTALL)
_NARGS_COUNT = re.compile(r"expected (\d+) arguments?")


class ArgumentParser(argparse.ArgumentParser):
    """``argparse.ArgumentParser`` with one-line errors, reading ``-1e6`` and ``-inf`` as values.

    A bad option is one line ``error: --option: <what is wrong> (expected
    <form>)`` on standard error and exit status 2, without the usage block
    (``--help`` prints it); an error that has no form to expect (an unknown
    option, a required one missing) ends in ``(see PROG --help)``. A value
    repeated in a message is cut at :data:`MAX_ECHO` characters. Sub-parsers
    (``add_subparsers``) are of the same class.

    Parameters
    ----------
    *args, **kwargs
        Those of ``argparse.ArgumentParser``; :func:`accept_negative_numbers`
        is applied to the new parser.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        accept_negative_numbers(self)

    def _get_value(self, action: argparse.Action, arg_string: str) -> Any:
        type_func = self._registry_get("type", action.type, action.type)
        if not callable(type_func):
            return super()._get_value(action, arg_string)
        try:
            return type_func(arg_string)
        except OptionValueError as exc:
            raise argparse.ArgumentError(action, f"{exc.problem} (expected {exc.expected})"
                                         ) from None
        except argparse.ArgumentTypeError as exc:
            raise argparse.ArgumentError(action, shorten(str(exc), 2 * MAX_ECHO)) from None
        except (TypeError, ValueError):
            if type_func in _BUILTIN_FORMS:
                raise argparse.ArgumentError(
                    action, f"{_shown(arg_string)} {_BUILTIN_PROBLEMS[type_func]} "
                            f"(expected {_BUILTIN_FORMS[type_func]})") from None
            name = getattr(type_func, "__name__", repr(type_func))
            raise argparse.ArgumentError(action, f"invalid {name} value: {_shown(arg_string)}"
                                         ) from None

    def _check_value(self, action: argparse.Action, value: Any) -> None:
        if action.choices is not None and value not in action.choices:
            choices = ", ".join(map(str, action.choices))
            raise argparse.ArgumentError(action, f"invalid choice: {_shown(value)} "
                                                 f"(expected one of {choices})")

    def error(self, message: str) -> NoReturn:
        """Print ``error: <option>: <what is wrong> (expected <form>)`` and exit with status 2.

        Parameters
        ----------
        message : str
            argparse's message (``argument --x: ...``, ``unrecognized arguments: ...``).
        """
        found = _ARGUMENT_ERROR.fullmatch(message)
        if found:
            names, problem = found.groups()
            count = _NARGS_COUNT.fullmatch(problem)
            if count:
                problem = f"wrong number of values (expected {count.group(1)} values)"
            line = f"{names.split('/')[-1]}: {_NARGS_PROBLEMS.get(problem, problem)}"
        elif message.startswith("unrecognized arguments: "):
            line = f"unrecognized arguments: {shorten(message.split(': ', 1)[1])}"
        elif message.startswith("the following arguments are required: "):
            line = f"{message.split(': ', 1)[1]}: not given (required)"
        else:
            line = message
        if "(expected " not in line:
            line += f" (see {self.prog} --help)"
        self.exit(EXIT_ERROR, f"error: {line}\n")


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise OptionValueError(f"{_shown(text)} is not a number",
                               "a number, such as 0.5 or 1e-3") from None


def finite_float(text: str) -> float:
    """argparse ``type``: a finite number (NaN and infinity are refused).

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    float
        The value.

    Raises
    ------
    OptionValueError
        For text that is not a finite number.
    """
    value = _number(text)
    if not math.isfinite(value):
        raise OptionValueError(f"{_shown(text)} is not a finite number", "a finite number")
    return value


def positive_float(text: str) -> float:
    """argparse ``type``: a finite number > 0.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    float
        The value.

    Raises
    ------
    OptionValueError
        For text that is not a finite number above 0.
    """
    value = _number(text)
    if not (math.isfinite(value) and value > 0.0):
        raise OptionValueError(f"{_shown(text)} is not a positive finite number",
                               "a finite number > 0")
    return value


def non_negative_float(text: str) -> float:
    """argparse ``type``: a finite number >= 0.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    float
        The value.

    Raises
    ------
    OptionValueError
        For text that is not a finite number, or a negative one.
    """
    value = _number(text)
    if not (math.isfinite(value) and value >= 0.0):
        raise OptionValueError(f"{_shown(text)} is not a non-negative finite number",
                               "a finite number >= 0")
    return value


def _int_at_least(text: str, low: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise OptionValueError(f"{_shown(text)} is not an integer", f"an integer >= {low}"
                               ) from None
    if value < low:
        raise OptionValueError(f"{_shown(text)} is below {low}", f"an integer >= {low}")
    return value


def non_negative_int(text: str) -> int:
    """argparse ``type``: an integer >= 0.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    int
        The value.

    Raises
    ------
    OptionValueError
        For text that is not an integer >= 0.
    """
    return _int_at_least(text, 0)


def positive_int(text: str) -> int:
    """argparse ``type``: an integer >= 1 (a count of threads, points ...).

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    int
        The value.

    Raises
    ------
    OptionValueError
        For text that is not an integer >= 1.
    """
    return _int_at_least(text, 1)


def add_output_argument(parser: Parser, default: str) -> None:
    """Add ``--out DIR``, the output folder, with this command's default.

    Also makes the parser read negative numbers as values (:func:`accept_negative_numbers`).

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option goes.
    default : str
        The command's default folder.
    """
    accept_negative_numbers(parser)
    parser.add_argument("--out", default=default, help="output folder")


def add_quiet_argument(parser: Parser, help: str = "no progress bar") -> None:
    """Add ``--quiet``.

    Parameters
    ----------
    parser : argparse.ArgumentParser or argument group
        Where the option goes.
    help : str
        The option's help text.
    """
    parser.add_argument("--quiet", action="store_true", help=help)


def _one_line_warning(message: Any, category: type, filename: str, lineno: int,
                      file: Any = None, line: str | None = None) -> None:
    print(f"warning: {message}", file=sys.stderr if file is None else file)


@contextmanager
def one_line_warnings() -> Iterator[None]:
    """While the block runs, user-facing warnings print as one line ``warning: ...``.

    Compiler warnings (:class:`model.compute.compiled.CompilerWarning`) and other
    ``UserWarning`` s (a cache file recomputed, ...) are what a command's user
    should read; other warnings keep Python's two-line format. The warning
    filters and ``warnings.showwarning`` are restored afterwards.

    Yields
    ------
    None
        Control to the block.
    """
    with warnings.catch_warnings():
        default_show = warnings.showwarning

        def show(message: Any, category: type, *rest: Any, **kw: Any) -> None:
            if issubclass(category, UserWarning):  # CompilerWarning is one
                _one_line_warning(message, category, *rest, **kw)
            else:
                default_show(message, category, *rest, **kw)

        warnings.showwarning = show
        yield


def run_main(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> int:
    """Run ``main`` and turn expected errors into a one-line message.

    ``ValueError``, :class:`model.workbench.errors.RunError` (such as
    :class:`model.simulation.SimulationError`),
    ``FileNotFoundError``, other ``OSError`` (a disk full:
    :class:`model.workbench.errors.DiskFullError`, naming the file) and
    ``MemoryError`` print
    ``error: ...`` and return :data:`EXIT_ERROR` (2). Ctrl-C prints
    ``interrupted`` and returns :data:`EXIT_INTERRUPTED` (130). While ``main``
    runs in the main thread, SIGTERM raises :class:`Terminated` (a
    ``KeyboardInterrupt``) there, so a long run can checkpoint as on Ctrl-C;
    then ``terminated`` is printed and :data:`EXIT_TERMINATED` (143) returned.
    Neither signal is raised inside CasADi's wrappers, which would drop it
    (:func:`model.workbench.signals.interrupts_raised`); the previous handlers are
    restored afterwards. A signal that arrived before, while the command's
    module was loading (:func:`model.workbench.signals.hold_signals`), is
    raised before ``main`` runs: ``interrupted before the command started;
    rerun`` (or ``terminated ...``), exit 130 or 143. Compiler warnings
    and other ``UserWarning`` s (cache notices, ...) are printed as one line
    ``warning: ...``; library-internal warnings keep Python's format.

    Parameters
    ----------
    main : callable
        A command's ``main(argv) -> int``.
    argv : sequence of str, optional
        Its arguments (default: ``sys.argv[1:]``, as ``main`` reads them).

    Returns
    -------
    int
        ``main``'s exit code, or the exit code of the error or signal.
    """
    try:
        with interrupts_raised(), one_line_warnings():
            return main(argv)
    except (ValueError, RunError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except DiskFullError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except OSError as exc:
        where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"error: {exc.strerror or exc}{where}", file=sys.stderr)
        return EXIT_ERROR
    except MemoryError:
        print("error: out of memory (ask for a shorter run or a larger time step)",
              file=sys.stderr)
        return EXIT_ERROR
    except HeldSignals as exc:
        print(f"{'terminated' if exc.terminated else 'interrupted'} before the command "
              "started; rerun", file=sys.stderr)
        return EXIT_TERMINATED if exc.terminated else EXIT_INTERRUPTED
    except Terminated:
        print("terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def flag_words(*parsers: argparse.ArgumentParser) -> dict[str, str]:
    """The flag of each setting a parser's options set, for :meth:`SettingError.reworded`.

    An option's ``dest`` is taken for the library's name of the setting it
    sets: ``{"index": "--index"}``; a ``store_true`` option ``--resume`` also
    gives ``{"resume=True": "--resume"}``, a ``store_false`` one
    ``{"dest=False": ...}``, and ``--no-pdf`` (``dest`` ``no_pdf``) ``{"pdf=False":
    "--no-pdf"}``.

    Parameters
    ----------
    *parsers : argparse.ArgumentParser
        The command's parsers (a later one wins for a ``dest`` that two share).

    Returns
    -------
    dict of str to str
        The words of each setting.
    """
    words: dict[str, str] = {}
    for parser in parsers:
        for action in parser._actions:
            longs = [o for o in action.option_strings if o.startswith("--")]
            if not longs or argparse.SUPPRESS in (action.dest, action.default):
                continue
            flag, dest = longs[0], action.dest
            words[dest] = flag
            if isinstance(action, argparse._StoreTrueAction):
                words[f"{dest}=True"] = flag
                if dest.startswith("no_"):
                    words[f"{dest[3:]}=False"] = flag
            elif isinstance(action, argparse._StoreFalseAction):
                words[f"{dest}=False"] = flag
    return words


def flags_in_errors(*parsers: Callable[[], argparse.ArgumentParser],
                    words: Mapping[str, str] | None = None
                    ) -> Callable[[Callable[..., int]], Callable[..., int]]:
    """Decorate a command's ``main``: its :class:`~model.workbench.errors.SettingError` s
    name flags.

    A library message names the settings a Python caller passes
    (``index must be an integer in 0..4``); under a command the same error
    names the flags that set them (``--index must be an integer in 0..4``).
    The flags come from the command's parsers (:func:`flag_words`), with
    ``words`` for the settings whose name is not an option's ``dest``.

    Parameters
    ----------
    *parsers : callable
        Functions building the command's parsers (called only on an error).
    words : mapping of str to str, optional
        More words of settings, for those whose name is not an option's
        ``dest`` (``{"names": "--case", "keep_results=False": "add --no-pdf"}``).

    Returns
    -------
    callable
        A decorator of ``main(argv) -> int``, which raises a ``ValueError``
        with the reworded message in place of a ``SettingError``.
    """
    def decorate(main: Callable[..., int]) -> Callable[..., int]:
        @functools.wraps(main)
        def command(*args: Any, **kwargs: Any) -> int:
            try:
                return main(*args, **kwargs)
            except SettingError as exc:
                flags = {**flag_words(*(build() for build in parsers)), **(words or {})}
                raise ValueError(exc.reworded(flags)) from None
        return command
    return decorate


MAX_SEEDS = 10_000
"""Most seeds one ``--seeds`` option takes."""


def parse_seeds(text: str, option: str = "--seeds") -> tuple[int, ...]:
    """Seeds from a list of numbers and ranges: ``"0-4"``, ``"0,2,7"``, ``"0-2,5"``.

    Parameters
    ----------
    text : str
        Comma-separated non-negative integers or inclusive ranges ``a-b``
        (``a <= b``); spaces are ignored.
    option : str
        Name used in messages.

    Returns
    -------
    tuple of int
        The seeds, increasing, each once.

    Raises
    ------
    ValueError
        One line naming the option, the bad entry and the expected form.
    """
    form = "expected numbers and ranges such as 0-4, 0,2,7 or 0-2,5"
    text = str(text).replace(" ", "")
    if not text:
        raise ValueError(f"{option} is empty; {form}")
    seeds: set[int] = set()
    for entry in text.split(","):
        parts = entry.split("-")
        if not entry or len(parts) > 2 or not all(p.isdigit() and p.isascii() for p in parts):
            raise ValueError(f"{option} {text!r}: bad entry {entry!r}; {form}")
        lo, hi = int(parts[0]), int(parts[-1])
        if lo > hi:
            raise ValueError(f"{option} {text!r}: range {entry!r} runs backwards; write "
                             f"{hi}-{lo}")
        if hi - lo + 1 > MAX_SEEDS or len(seeds) + hi - lo + 1 > MAX_SEEDS:
            raise ValueError(f"{option} {text!r}: more than {MAX_SEEDS} seeds")
        seeds.update(range(lo, hi + 1))
    return tuple(sorted(seeds))
