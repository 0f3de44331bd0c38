"""Run a command's ``main(argv)`` in the test's process, as ``python -m`` would, and
signal a command running in its own process once it has started working.

:func:`model.workbench.cli.run_main` gives the exit code and the one-line
``error: ...`` of expected errors; argparse's own refusals (``SystemExit``)
give their code too. Standard output and error are read from ``capsys``.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from model.workbench.cli import run_main

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Run:
    """Exit code and captured streams of one in-process run."""

    returncode: int
    stdout: str
    stderr: str


def run_in_process(main: Callable[[Sequence[str] | None], int], argv: Sequence[str],
                   capsys) -> Run:
    """``main(argv)`` through ``run_main``, with its exit code (argparse's included) and the
    text it wrote (read and cleared from ``capsys``)."""
    capsys.readouterr()  # what came before is not this run's
    try:
        code = run_main(main, list(argv))
    except SystemExit as exc:  # argparse refused an option
        code = exc.code if isinstance(exc.code, int) else 2
    captured = capsys.readouterr()
    return Run(code, captured.out, captured.err)


def exit_code(main: Callable[[Sequence[str] | None], int], argv: Sequence[str]) -> int:
    """:func:`model.workbench.cli.run_main`'s exit code, or argparse's for an option it refuses."""
    try:
        return run_main(main, list(argv))
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else 2


def one_error_line(capsys) -> str:
    """The one line ``error: ...`` a refused command wrote to standard error, checked to be
    alone and free of a traceback or a NumPy repr."""
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err and "np.float64" not in err, err
    return lines[0]


def option_error(main: Callable[[Sequence[str] | None], int], argv: Sequence[str],
                 capsys) -> str:
    """The one line ``error: --option: ...`` of a command refusing an option in ``argv``,
    checked: exit status 2, no usage block, nothing on standard output, the line at most
    a few hundred characters."""
    run = run_in_process(main, argv, capsys)
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert run.returncode == 2 and len(lines) == 1 and lines[0].startswith("error: "), run
    assert "usage:" not in run.stderr and "Traceback" not in run.stderr and not run.stdout, run
    assert len(lines[0]) < 600, lines[0]
    return lines[0]


PROGRESS_BAR = re.compile(r"^[^\r\n]*?\d+%\|[^\]]*\]")
"""A tqdm progress bar drawn at the start of a line (``desc:  40%|####  | 4/10 [...]``)."""


def message_lines(stderr: str) -> list[str]:
    """The lines of ``stderr`` without the progress bars drawn on them."""
    lines = (PROGRESS_BAR.sub("", ln) for ln in re.split(r"[\r\n]+", stderr))
    return [ln for ln in lines if ln.strip()]


def signal_once_working(module: str, args: Sequence[str],
                        sig: int = signal.SIGTERM) -> tuple[int, str]:
    """Run ``python -m MODULE ARGS`` and send ``sig`` as soon as it writes to standard
    error (a progress bar, drawn once the work has started: the commands write nothing
    there before, but errors); its exit code and standard error. Fails, never skips, if
    the run ends before the signal."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", module, *args], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    chunks: list[bytes] = []
    started = threading.Event()

    def read() -> None:
        while True:
            chunk = proc.stderr.read1(4096)
            if not chunk:
                break
            chunks.append(chunk)
            started.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert started.wait(120), f"{module} wrote nothing within 120 s"
        assert proc.poll() is None, (f"{module} ended before the signal",
                                     b"".join(chunks).decode(errors="replace"))
        proc.send_signal(sig)
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        reader.join(10)
    return proc.returncode, b"".join(chunks).decode(errors="replace")


def signal_when(module: str, args: Sequence[str], ready: Callable[[], bool],
                sig: int = signal.SIGTERM, timeout: float = 120.0) -> tuple[int, str]:
    """Run ``python -m MODULE ARGS`` and send ``sig`` as soon as ``ready()`` holds (a
    checkpoint on disk ...); its exit code and standard error. Fails, never skips, if the run
    ends before the signal or ``ready()`` never holds within ``timeout`` [s]."""
    proc = subprocess.Popen([sys.executable, "-m", module, *args], cwd=ROOT,
                            env={**os.environ, "PYTHONPATH": str(ROOT)},
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + timeout
        while not ready():
            assert proc.poll() is None, ("the run ended before the signal", proc.communicate())
            assert time.monotonic() < deadline, f"not ready to signal within {timeout:g} s"
            time.sleep(0.02)
        os.kill(proc.pid, sig)
        _, err = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err
