"""Run the tasks of :func:`model.workbench.processes.run_in_processes` in the test's process.

A test whose subject is what several seeds (or sensitivity jobs) produce, not how
worker processes run them, builds its folders with :func:`tasks_in_this_process`:
the tasks run one after the other here, each result handed to ``on_result`` as
the workers would, without starting (and importing the workbench into) a
spawned process per worker. The process machinery itself (spawn, signals, a
worker killed, results equal to a single run) keeps its own tests:
``tests/model/workbench/test_processes.py``, ``tests/tuning/seeds/test_seeds.py``,
``tests/analysis/sensitivity/test_sensitivity.py``.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import Any, Callable, Iterable, Iterator, Sequence

import pytest

from model.workbench.processes import task_failed

USERS = ("tuning.seeds.run", "analysis.sensitivity.run")
"""Modules that import ``run_in_processes`` by name (each is patched)."""


def run_here(tasks: Iterable[tuple[Any, Callable[..., Any], Sequence[Any]]],
             on_result: Callable[[Any, Any], None], *, processes: int,
             what: Callable[[Any], str] = str,
             kept: str = "finished runs are kept: continue with resume=True",
             on_error: Callable[[Any, Exception], None] | None = None,
             on_message: Callable[[Any], None] | None = None,
             progress: Callable[[int, int], None] | None = None, **_: Any) -> None:
    """:func:`~model.workbench.processes.run_in_processes` with the tasks run in turn here.

    Same arguments, same hand-over of results and of failures
    (:func:`~model.workbench.processes.task_failed`); the tasks' messages are
    not sent (``send_message`` does nothing outside a worker).
    """
    tasks = list(tasks)
    if int(processes) < 1:
        raise ValueError(f"processes must be at least 1, got {processes}")
    for finished, (label, function, args) in enumerate(tasks, start=1):
        try:
            got = function(*args)
        except Exception as exc:
            task_failed(label, exc, what=what, kept=kept, on_error=on_error)
        else:
            on_result(label, got)
        if progress is not None:
            progress(finished, len(tasks))


@contextmanager
def tasks_in_this_process() -> Iterator[None]:
    """Within the block, :data:`USERS` run their tasks with :func:`run_here`."""
    with pytest.MonkeyPatch.context() as patch:
        for module in USERS:
            patch.setattr(f"{module}.run_in_processes", run_here)
        yield
