"""model.workbench.signals: SIGINT / SIGTERM are raised, and never inside CasADi's wrappers."""

import signal
import time

import casadi as ca
import pytest

from model.workbench.signals import RETRY_S, Terminated, interrupts_raised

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
