"""model.workbench.cli: negative numbers as option values, one-line errors of
``run_main``, SIGTERM as an interrupt with exit code 143."""

import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def test_parser_accepts_negative_numbers_in_scientific_notation():
    from model.workbench.cli import ArgumentParser
    p = ArgumentParser()
    p.add_argument("--bounds", type=float, nargs=2)
    p.add_argument("--x", type=float)
    args = p.parse_args(["--bounds", "-1e6", "1e6", "--x", "-2.5E-3"])
    assert args.bounds == [-1e6, 1e6] and args.x == -2.5e-3
    assert p.parse_args(["--x", "-inf"]).x == float("-inf")
    with pytest.raises(SystemExit):  # an option is still an option
        p.parse_args(["--bounds", "-1e6", "--x"])


def test_run_main_os_and_memory_errors_are_one_line(capsys):
    from model.workbench.cli import run_main

    def directory(argv):
        raise IsADirectoryError(21, "Is a directory", "/tmp/x")

    def memory(argv):
        raise MemoryError()

    assert run_main(directory, []) == 2
    assert capsys.readouterr().err == "error: Is a directory: /tmp/x\n"
    assert run_main(memory, []) == 2
    assert capsys.readouterr().err.startswith("error: out of memory")


_SIGTERM_SCRIPT = textwrap.dedent("""
    import sys, time
    from model.workbench.cli import run_main
    def main(argv):
        try:
            print("ready", flush=True)
            time.sleep(60)
        except KeyboardInterrupt:
            print("checkpointed", flush=True)
            raise
        return 0
    raise SystemExit(run_main(main))
""")


@pytest.mark.slow
def test_sigterm_is_an_interrupt_then_exit_143():
    """SIGTERM, sent once the process says it is ready, is a KeyboardInterrupt there."""
    proc = subprocess.Popen([sys.executable, "-c", _SIGTERM_SCRIPT], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert proc.stdout.readline().strip() == "ready"
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 143
    assert out.strip() == "checkpointed" and err == "terminated\n"


def test_run_main_restores_the_sigterm_handler():
    from model.workbench.signals import Terminated
    from model.workbench.cli import run_main
    before = signal.getsignal(signal.SIGTERM)
    assert run_main(lambda argv: 0, []) == 0
    assert signal.getsignal(signal.SIGTERM) == before
    assert issubclass(Terminated, KeyboardInterrupt)


def _error_of(parser, argv, capsys):
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        parser.parse_args(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1 and "usage:" not in err, err
    return err.strip()


def _parser():
    from model.workbench.cli import (ArgumentParser, finite_float, non_negative_float,
                                     non_negative_int, positive_float, positive_int)
    p = ArgumentParser(prog="python -m tool")
    p.add_argument("--count", type=positive_int)
    p.add_argument("--seed", type=non_negative_int)
    p.add_argument("--x", type=finite_float)
    p.add_argument("--step", type=positive_float)
    p.add_argument("--gain", type=non_negative_float)
    p.add_argument("--n", type=int)
    p.add_argument("--f", type=float)
    p.add_argument("--plant", choices=("passive", "active"))
    p.add_argument("--bounds", type=float, nargs=2)
    p.add_argument("--out", required=True)
    return p


@pytest.mark.parametrize("argv,line", [
    (["--count", "0"], "error: --count: '0' is below 1 (expected an integer >= 1)"),
    (["--count", "nan"], "error: --count: 'nan' is not an integer (expected an integer >= 1)"),
    (["--seed", "1.5"], "error: --seed: '1.5' is not an integer (expected an integer >= 0)"),
    (["--x", "nan"], "error: --x: 'nan' is not a finite number (expected a finite number)"),
    (["--x", "abc"], "error: --x: 'abc' is not a number (expected a number, such as 0.5 or 1e-3)"),
    (["--step", "-inf"], "error: --step: '-inf' is not a positive finite number "
                         "(expected a finite number > 0)"),
    (["--gain", "-1e6"], "error: --gain: '-1e6' is not a non-negative finite number "
                         "(expected a finite number >= 0)"),
    (["--n", "1e11"], "error: --n: '1e11' is not an integer (expected an integer, such as 12)"),
    (["--f", "one"], "error: --f: 'one' is not a number (expected a number, such as 0.5 or 1e-3)"),
    (["--plant", "nosuch"], "error: --plant: invalid choice: 'nosuch' "
                            "(expected one of passive, active)"),
    (["--count"], "error: --count: no value given (expected one value)"),
    (["--bounds", "1"], "error: --bounds: wrong number of values (expected 2 values)"),
    ([], "error: --out: not given (required) (see python -m tool --help)"),
    (["--out", "x", "--nosuch"], "error: unrecognized arguments: --nosuch "
                                 "(see python -m tool --help)"),
])
def test_a_bad_option_is_one_line_with_the_form_expected(capsys, argv, line):
    argv = argv if "--out" in argv or not argv else argv + ["--out", "x"]
    assert _error_of(_parser(), argv, capsys) == line


def test_help_still_prints_the_usage(capsys):
    with pytest.raises(SystemExit) as exc:
        _parser().parse_args(["--help"])
    assert exc.value.code == 0 and capsys.readouterr().out.startswith("usage: python -m tool")


def test_a_long_value_is_cut_in_the_message(capsys):
    from model.workbench.validation import MAX_ECHO, shorten
    line = _error_of(_parser(), ["--out", "x", "--count", "9" * 10**6], capsys)
    assert len(line) < MAX_ECHO + 100 and "..." in line and line.startswith("error: --count: '999")
    line = _error_of(_parser(), ["--out", "x", "--plant", "p" * 10**6], capsys)
    assert len(line) < MAX_ECHO + 100 and line.endswith("(expected one of passive, active)")
    line = _error_of(_parser(), ["--out", "x", "-" * 10**6], capsys)
    assert len(line) < MAX_ECHO + 100, line
    assert shorten("abc", 5) == "abc" and shorten("abcdefgh", 5) == "ab..."


def test_sub_parsers_are_of_the_same_class(capsys):
    from model.workbench.cli import ArgumentParser, positive_int
    p = ArgumentParser(prog="python -m tool")
    sub = p.add_subparsers(dest="what", required=True)
    s = sub.add_parser("run")
    s.add_argument("--cycles", type=positive_int)
    assert isinstance(s, ArgumentParser)
    assert _error_of(p, ["run", "--cycles", "0"], capsys) == \
        "error: --cycles: '0' is below 1 (expected an integer >= 1)"
    assert _error_of(p, ["walk"], capsys) == \
        "error: what: invalid choice: 'walk' (expected one of run)"


def test_a_type_function_of_another_module_keeps_its_message(capsys):
    import argparse
    from model.workbench.cli import ArgumentParser

    def odd(text):
        raise argparse.ArgumentTypeError(f"{text!r} is not odd")

    p = ArgumentParser(prog="python -m tool")
    p.add_argument("--odd", type=odd)
    assert _error_of(p, ["--odd", "2"], capsys) == \
        "error: --odd: '2' is not odd (see python -m tool --help)"
