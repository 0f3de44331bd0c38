"""Delivery of SIGINT and SIGTERM to a command line as exceptions that are not lost.

Python runs a signal handler between two bytecodes of the main thread, so the
exception it raises can land inside Python code that a C extension called
back: CasADi's SWIG wrappers call ``shape``, ``size2``, ... while converting
arguments, and an exception raised there is taken as "this overload does not
fit" and dropped. A ``kill PID`` during ``build_plant`` was lost that way and
the command ran on to the end (seen in a CI run of
``tests/analysis/test_reliability.py``; the stack of the dropped raise ended in
``casadi.py``, ``GenSX.size2``).

:func:`interrupts_raised` therefore does not raise while the innermost frame
belongs to CasADi's Python wrappers: it raises the signal again
:data:`RETRY_S` later (``SIGALRM``), through whatever handler is installed
then, until it arrives in other code. The state lives in the context manager;
none is global.

A command's module calls :func:`hold_signals` as its first statement when it
runs as ``__main__``, before its imports (CasADi, NumPy ... take most of a
second): until :func:`interrupts_raised` takes over, SIGINT and SIGTERM are
only recorded, never lost (a background job starts with SIGINT ignored) nor
fatal without a word (SIGTERM's default action), and the first signal held is
raised as soon as :func:`interrupts_raised` is entered
(:func:`model.workbench.cli.run_main`, before ``main`` runs).
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from types import FrameType
from typing import Any, Iterator

__all__ = ["RETRY_S", "Terminated", "interrupts_raised", "hold_signals", "HeldSignals"]

RETRY_S = 0.005
"""Delay before a signal that arrived inside CasADi's wrappers is raised [s]."""

_WRAPPER_PACKAGES = ("casadi",)
"""Top-level packages whose Python frames may be called back from C code that
drops exceptions."""


class Terminated(KeyboardInterrupt):
    """Raised in the main thread by SIGTERM while :func:`model.workbench.cli.run_main` runs.

    A subclass of ``KeyboardInterrupt``: code that checkpoints and re-raises
    on Ctrl-C does the same on ``kill PID``.
    """


class HeldSignals(KeyboardInterrupt):
    """Raised by :func:`interrupts_raised` on entry for a signal that :func:`hold_signals`
    held: the command was interrupted before its ``main`` started.

    A subclass of ``KeyboardInterrupt``; :attr:`terminated` tells SIGTERM from SIGINT.

    Parameters
    ----------
    signum : int
        The signal held (``signal.SIGINT`` or ``signal.SIGTERM``).
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = int(signum)

    @property
    def terminated(self) -> bool:
        """Whether the signal was SIGTERM."""
        return self.signum == signal.SIGTERM


class _Holder:
    """The handler :func:`hold_signals` installs: it records each signal, in order."""

    def __init__(self, previous: dict) -> None:
        self.previous, self.held = previous, []

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        self.held.append(signum)


def hold_signals() -> None:
    """From now on until :func:`interrupts_raised` is entered, record SIGINT and SIGTERM.

    The first signal recorded is raised by :func:`interrupts_raised` on entry
    (as :class:`HeldSignals`); on its exit the handlers that were there before
    this call come back. Outside the main thread this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        return
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    holder = _Holder(previous)
    for sig in previous:
        signal.signal(sig, holder)


def _in_wrapper(frame: FrameType | None) -> bool:
    """Whether ``frame`` is in a package whose C code may drop exceptions.

    The frames of this module's own handlers are looked through: a retry timer
    that fires while a handler still runs (a loaded machine can hold a handler
    past :data:`RETRY_S`) would otherwise raise from the handler's frame into
    the wrapper it interrupted.
    """
    while frame is not None and frame.f_globals.get("__name__") == __name__:
        frame = frame.f_back
    if frame is None:
        return False
    module = frame.f_globals.get("__name__", "")
    return module.split(".", 1)[0] in _WRAPPER_PACKAGES


@contextmanager
def interrupts_raised() -> Iterator[None]:
    """While the block runs, SIGINT raises ``KeyboardInterrupt`` and SIGTERM
    :class:`Terminated` in the main thread, never inside CasADi's wrappers.

    Outside the main thread this does nothing. The previous SIGINT, SIGTERM
    and SIGALRM handlers and the real-time interval timer are restored on
    exit (those before :func:`hold_signals`, if it ran).

    Yields
    ------
    None
        Control to the block.

    Raises
    ------
    HeldSignals
        On entry, when :func:`hold_signals` recorded a signal; the block does not run.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    deferred: list[int] = []   # signals that arrived inside a wrapper

    def on_signal(signum: int, frame: FrameType | None) -> None:
        if _in_wrapper(frame):
            deferred.append(signum)
            signal.setitimer(signal.ITIMER_REAL, RETRY_S)
            return
        raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()

    def on_alarm(signum: int, frame: FrameType | None) -> None:
        if deferred and _in_wrapper(frame):
            # still inside a wrapper: the exception raised from here would land
            # there and be dropped as well
            signal.setitimer(signal.ITIMER_REAL, RETRY_S)
            return
        if deferred:
            # through the handler installed now (a section that defers signals
            # itself, such as a checkpoint, keeps doing so)
            signal.raise_signal(deferred.pop(0))

    previous: dict[int, Any] = {}
    held: list[int] = []
    for sig, handler in ((signal.SIGINT, on_signal), (signal.SIGTERM, on_signal),
                         (signal.SIGALRM, on_alarm)):
        previous[sig] = signal.signal(sig, handler)
        if isinstance(previous[sig], _Holder):  # hold_signals ran: its signals, its handlers
            held = previous[sig].held
            previous[sig] = previous[sig].previous[sig]
    timer = signal.setitimer(signal.ITIMER_REAL, 0)
    try:
        if held:
            raise HeldSignals(held[0])
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        for sig, handler in previous.items():
            signal.signal(sig, signal.SIG_DFL if handler is None else handler)
        if timer[0] > 0:
            signal.setitimer(signal.ITIMER_REAL, *timer)
