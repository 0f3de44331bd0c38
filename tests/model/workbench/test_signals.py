"""model.workbench.signals: SIGINT / SIGTERM are raised, and never inside CasADi's wrappers;
held from the first statement of every command until ``run_main`` raises them."""

import ast
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import casadi as ca
import pytest

from model.workbench.cli import run_main
from model.workbench.signals import (RETRY_S, HeldSignals, Terminated, hold_signals,
                                     interrupts_raised)
from tests.cli import message_lines
from tests.test_startup import ROOT, command_lines

# Code that runs with a CasADi module's globals, the way SWIG calls back into
# casadi.py, and drops any exception, the way SWIG's overload resolution does.
WRAPPER = compile("""
def busy(sig):
    try:
        signal.raise_signal(sig)
        for _ in range(1000):
            pass
        return "finished"
    except BaseException:
        return "dropped"
""", "<casadi wrapper>", "exec")


def _wrapper_function():
    scope = {"__name__": "casadi.casadi", "signal": signal}
    exec(WRAPPER, scope)
    return scope["busy"]


# The same, busy long enough for the retry timer to fire while it still runs.
LONG_WRAPPER = compile("""
def busy(sig):
    try:
        signal.raise_signal(sig)
        t0 = time.monotonic()
        while time.monotonic() - t0 < 50 * RETRY_S:
            pass
        return "finished"
    except BaseException:
        return "dropped"
""", "<casadi wrapper>", "exec")


def _long_wrapper_function():
    scope = {"__name__": "casadi.casadi", "signal": signal, "time": time, "RETRY_S": RETRY_S}
    exec(LONG_WRAPPER, scope)
    return scope["busy"]


@pytest.mark.parametrize("sig, kind", [(signal.SIGTERM, Terminated),
                                       (signal.SIGINT, KeyboardInterrupt)])
def test_a_signal_still_inside_a_wrapper_at_the_retry_waits_again(sig, kind):
    """The retry, when it too lands inside a wrapper, is deferred again, not dropped there."""
    busy = _long_wrapper_function()
    with pytest.raises(kind):
        with interrupts_raised():
            assert busy(sig) == "finished"
            t0 = time.monotonic()
            while time.monotonic() - t0 < 5:
                time.sleep(0.001)


# A wrapper during which a handler of model.workbench.signals is itself interrupted by
# the retry timer: the alarm's frame is the handler's, called from the wrapper.
NESTED_WRAPPER = compile("""
def busy(sig, alarm_inside_a_handler):
    try:
        signal.raise_signal(sig)
        alarm_inside_a_handler()
        return "finished"
    except BaseException:
        return "dropped"
""", "<casadi wrapper>", "exec")

IN_A_HANDLER = compile("""
def alarm_inside_a_handler():
    signal.getsignal(signal.SIGALRM)(signal.SIGALRM, sys._getframe())
""", "<handler>", "exec")


@pytest.mark.parametrize("sig, kind", [(signal.SIGTERM, Terminated),
                                       (signal.SIGINT, KeyboardInterrupt)])
def test_a_retry_that_fires_inside_a_handler_looks_through_it_to_the_wrapper(sig, kind):
    """On a loaded machine the retry timer can fire while a handler still runs; the
    handler's frame is looked through, so the wrapper it interrupted still defers."""
    import sys
    wrapper = {"__name__": "casadi.casadi", "signal": signal}
    exec(NESTED_WRAPPER, wrapper)
    handler = {"__name__": "model.workbench.signals", "signal": signal, "sys": sys}
    exec(IN_A_HANDLER, handler)
    with pytest.raises(kind):
        with interrupts_raised():
            assert wrapper["busy"](sig, handler["alarm_inside_a_handler"]) == "finished"
            t0 = time.monotonic()
            while time.monotonic() - t0 < 5:
                time.sleep(0.001)


@pytest.mark.parametrize("sig, kind", [(signal.SIGTERM, Terminated),
                                       (signal.SIGINT, KeyboardInterrupt)])
def test_a_signal_inside_a_wrapper_is_raised_after_it(sig, kind):
    busy = _wrapper_function()
    with pytest.raises(kind):
        with interrupts_raised():
            assert busy(sig) == "finished"          # not raised (and dropped) in there
            t0 = time.monotonic()
            while time.monotonic() - t0 < 5:        # raised here, a few ms later
                time.sleep(0.001)
    assert time.monotonic() - t0 < 1


def test_without_the_guard_the_wrapper_drops_the_signal():
    """The fault the guard exists for: Python's own handler raises in there."""
    busy = _wrapper_function()
    previous = signal.signal(signal.SIGTERM, lambda *a: (_ for _ in ()).throw(Terminated()))
    try:
        assert busy(signal.SIGTERM) == "dropped"
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_a_signal_in_other_code_is_raised_at_once():
    with pytest.raises(Terminated):
        with interrupts_raised():
            signal.raise_signal(signal.SIGTERM)
            for _ in range(100):
                pass
            raise AssertionError("not raised")


def test_handlers_and_timer_are_restored():
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM, signal.SIGALRM)}
    signal.setitimer(signal.ITIMER_REAL, 100)
    signal.signal(signal.SIGALRM, lambda *a: None)
    alarm = signal.getsignal(signal.SIGALRM)
    try:
        with interrupts_raised():
            ca.SX.sym("x") * 2
        assert signal.getsignal(signal.SIGINT) is before[signal.SIGINT]
        assert signal.getsignal(signal.SIGTERM) is before[signal.SIGTERM]
        assert signal.getsignal(signal.SIGALRM) is alarm
        assert 90 < signal.getitimer(signal.ITIMER_REAL)[0] <= 100
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, before[signal.SIGALRM])


@pytest.mark.parametrize("sig, code, line", [
    (signal.SIGTERM, 143, "terminated before the command started; rerun"),
    (signal.SIGINT, 130, "interrupted before the command started; rerun")])
def test_a_signal_held_while_loading_ends_the_command_before_main(sig, code, line, capsys):
    """What arrives between a command's first statement and ``run_main`` is neither lost nor
    fatal without a word: ``main`` does not run, the line says to rerun; the handlers of
    before the hold come back."""
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    called = []
    try:
        hold_signals()
        signal.raise_signal(sig)   # held: nothing happens here
        signal.raise_signal(signal.SIGINT if sig == signal.SIGTERM else signal.SIGTERM)
        assert run_main(lambda argv: called.append(argv) or 0, []) == code
    finally:
        after = {s: signal.getsignal(s) for s in before}
        for s_, h in before.items():
            signal.signal(s_, h)
    assert called == [] and capsys.readouterr().err == line + "\n"
    assert after == before


def test_without_a_held_signal_the_hold_changes_nothing(capsys):
    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        hold_signals()
        assert run_main(lambda argv: 0, []) == 0
        with pytest.raises(Terminated) as info:
            with interrupts_raised():      # a signal after the hold's end is raised as ever
                signal.raise_signal(signal.SIGTERM)
                for _ in range(100):
                    pass
        assert not isinstance(info.value, HeldSignals)
    finally:
        for s_, h in before.items():
            signal.signal(s_, h)


def _first_statements(path: Path) -> list[ast.stmt]:
    body = ast.parse(path.read_text()).body
    return [n for n in body if not (isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant))
            and not (isinstance(n, ast.ImportFrom) and n.module == "__future__")]


@pytest.mark.parametrize("module", command_lines())
def test_every_command_holds_signals_before_its_imports(module):
    """The first statements of a command's module import and call ``hold_signals`` (under
    ``if __name__ == "__main__"`` in a module that is also a library's import)."""
    parts = module.split(".")
    path = ROOT.joinpath(*parts, "__main__.py")
    if not path.exists():
        path = ROOT.joinpath(*parts[:-1], parts[-1] + ".py")
    first, second = _first_statements(path)[:2]
    assert isinstance(first, ast.ImportFrom) and first.module == "model.workbench.signals"
    call = second.body[0] if isinstance(second, ast.If) else second
    if isinstance(second, ast.If):
        assert ast.unparse(second.test) == "__name__ == '__main__'"
    assert ast.unparse(call) == "hold_signals()"


def _catches(pid: int, sig: int) -> bool:
    """Whether process ``pid`` has a handler of its own for ``sig`` (``/proc``'s SigCgt)."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("SigCgt:"):
                return bool(int(line.split()[1], 16) >> (sig - 1) & 1)
    except OSError:
        pass
    return False


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # as a shell's background job starts


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads /proc")
def test_a_signal_before_the_first_checkpoint_gives_its_exit_code_and_a_rerun_line(tmp_path):
    """Two moments before the first checkpoint: as soon as the command's first statement has
    run (its imports still loading: SIGTERM, and SIGINT into a process that inherited it
    ignored, as a shell's background job does), and once the tuning has started (its
    progress bar drawn, the first cycle not finished). Exit 143 / 130 and one line saying to
    rerun; nothing written but the folder's lock. Four runs at once, to keep it short (the
    moment after the first checkpoint: tests/tuning/test_abc_cli.py, pareto/test_cli.py)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    small = {"tuning.abc": ["--food-sources", "2", "--cycles", "1", "--horizon", "0.5"],
             "tuning.pareto": ["--budget", "16", "--pop-size", "8", "--horizon", "0.5"],
             "working": ["--food-sources", "12", "--cycles", "3", "--horizon", "3", "--no-pdf"]}
    started = "before the command started; rerun"
    cases = [("tuning.abc", signal.SIGTERM, 143, "terminated " + started),
             ("tuning.abc", signal.SIGINT, 130, "interrupted " + started),
             ("tuning.pareto", signal.SIGTERM, 143, "terminated " + started),
             ("working", signal.SIGINT, 130, "interrupted before the first checkpoint; rerun")]
    procs = []
    for n, (module, sig, _, _) in enumerate(cases):
        quiet = [] if module == "working" else ["--quiet"]
        procs.append(subprocess.Popen(
            [sys.executable, "-m", module.replace("working", "tuning.abc"), *small[module],
             *quiet, "--out", str(tmp_path / str(n))],
            cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
            preexec_fn=_ignore_sigint if sig == signal.SIGINT else None))
    first = {}
    try:
        for n, (proc, (module, sig, _, _)) in enumerate(zip(procs, cases)):
            deadline = time.monotonic() + 60
            while not _catches(proc.pid, signal.SIGTERM):
                assert proc.poll() is None and time.monotonic() < deadline, module
                time.sleep(0.002)
            if module == "working":  # the progress bar is drawn once the tuning has started
                first[n] = os.read(proc.stderr.fileno(), 4096)
                assert not (tmp_path / str(n) / "checkpoint.json").exists()
            proc.send_signal(sig)
        ends = [first.get(n, b"") + proc.communicate(timeout=120)[1]
                for n, proc in enumerate(procs)]
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
    for n, (proc, (module, sig, code, line), err) in enumerate(zip(procs, cases, ends)):
        err = err.decode(errors="replace")
        assert proc.returncode == code and message_lines(err) == [line], (module, sig, err)
        assert "Traceback" not in err
        left = sorted(p.name for p in (tmp_path / str(n)).glob("*"))
        assert set(left) <= ({".lock"} if module == "working" else set()), (module, left)
