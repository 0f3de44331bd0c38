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
