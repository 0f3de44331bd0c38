"""model.workbench.processes: a full disk in one task stops them all; workers and child
commands die with their parent, even when it is killed with SIGKILL."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from model.workbench.errors import DiskFullError
from model.workbench.processes import run_in_processes

ROOT = Path(__file__).resolve().parents[3]


def _full(path: str) -> None:
    raise DiskFullError(errno.ENOSPC, f"no space left on device for {path}", path)


def _children(pid: int) -> set[int]:
    """The processes whose parent is ``pid`` (read from ``/proc``)."""
    found = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                found.add(int(entry.name))
    return found


def _cmdline(pid: int) -> bytes:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return b""


def _alive(pids: set[int]) -> set[int]:
    alive = set()
    for p in pids:
        try:
            state = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            alive.add(p)
    return alive


def test_a_full_disk_in_one_task_ends_the_call_even_with_on_error():
    """A task that found the disk full ends the call at once, naming the task, instead of
    handing the next tasks the same disk (``on_error`` is for a task's own failure); the
    tasks already queued to the stopped worker do not run either."""
    failed, before = [], _alive(_children(os.getpid()))
    t0 = time.monotonic()
    with pytest.raises(DiskFullError, match=r"^seed 1: no space left on device for /x/a\.json$"):
        run_in_processes([(1, _full, ("/x/a.json",)), *[(n, time.sleep, (60,)) for n in (2, 3, 4)]],
                         lambda *a: None, processes=1,
                         what=lambda s: f"seed {s}", on_error=lambda s, e: failed.append(s))
    assert time.monotonic() - t0 < 30 and failed == []
    started = _alive(_children(os.getpid())) - before
    assert {p for p in started if b"resource_tracker" not in _cmdline(p)} == set()


_PARENT = """
import subprocess, sys, time
from model.workbench.processes import parent_death_signal, run_in_processes
child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"],
                         preexec_fn=parent_death_signal())
run_in_processes([(n, time.sleep, (120,)) for n in range(2)], lambda *a: None, processes=2)
"""


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="PR_SET_PDEATHSIG is Linux's")
def test_kill_9_of_the_parent_leaves_no_worker_and_no_child_command():
    proc = subprocess.Popen([sys.executable, "-c", _PARENT], cwd=ROOT,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        deadline = time.monotonic() + 60
        while len(workers := _alive(_children(proc.pid))) < 4:  # workers, tracker, command
            assert proc.poll() is None and time.monotonic() < deadline, workers
            time.sleep(0.05)
        time.sleep(0.3)  # the workers past their initializer
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
        deadline = time.monotonic() + 5
        while _alive(workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        left = _alive(workers)
    finally:
        if proc.poll() is None:
            proc.kill()
    for p in left:  # do not leave them behind when the test fails
        os.kill(p, signal.SIGKILL)
    assert left == set(), "workers outlived their parent's kill -9"
