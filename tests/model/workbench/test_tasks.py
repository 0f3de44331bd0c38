"""The one Dask task runner (:func:`model.workbench.dask.run_tasks`) and the one progress bar
(:func:`model.workbench.progress.progress_bar`), on a loopback LocalCluster."""

from __future__ import annotations

import io
import re
import sys
import threading
import time

import pytest

from model.workbench.dask import run_tasks, task_failure
from model.workbench.progress import progress_bar
from tests.loopback import local_cluster

_RELEASE = threading.Event()


def _square(x: int) -> int:
    return x * x


def _refuse(x: int) -> int:
    raise ValueError(f"{x} is odd")


def _crash(x: int) -> int:
    raise RuntimeError("worker lost\nsecond line")


def _wait(x: int) -> int:
    _RELEASE.wait(30.0)
    return x


@pytest.fixture(scope="module")
def client():
    pytest.importorskip("distributed")
    with local_cluster(n_workers=2) as (_, c):
        yield c


def test_every_result_is_handed_over_with_its_label_and_progress(client):
    got, ticks = {}, []
    run_tasks(client, [(f"t{x}", _square, (x,)) for x in range(5)],
              lambda label, value: got.__setitem__(label, value),
              progress=lambda n, total: ticks.append((n, total)))
    assert got == {f"t{x}": x * x for x in range(5)}
    assert ticks == [(n, 5) for n in range(1, 6)]


def test_a_failing_task_is_one_line_naming_it(client):
    with pytest.raises(ValueError, match=r"^seed 3: 3 is odd$"):
        run_tasks(client, [(3, _refuse, (3,))], lambda *_: None, what=lambda s: f"seed {s}")
    with pytest.raises(ValueError, match=r"^seed 4: the run on the Dask cluster failed "
                                         r"\(RuntimeError: worker lost\); finished seeds are "
                                         r"kept$"):
        run_tasks(client, [(4, _crash, (4,))], lambda *_: None, what=lambda s: f"seed {s}",
                  kept="finished seeds are kept")


def test_on_error_keeps_the_others_going(client):
    got, failed = {}, {}
    run_tasks(client, [(1, _square, (1,)), (2, _crash, (2,)), (3, _square, (3,))],
              lambda label, value: got.__setitem__(label, value),
              on_error=lambda label, exc: failed.__setitem__(label, task_failure(exc)))
    assert got == {1: 1, 3: 9}
    assert failed == {2: "the run on the Dask cluster failed (RuntimeError: worker lost)"}


def test_the_unfinished_tasks_are_cancelled_when_the_wait_ends_early(client):
    _RELEASE.clear()
    submitted = []

    class Recording:
        """The client, recording the futures it makes."""

        def submit(self, *args, **kwargs):
            submitted.append(client.submit(*args, **kwargs))
            return submitted[-1]

        def cancel(self, futures):
            return client.cancel(futures)

    def stop(label, value):
        raise KeyboardInterrupt

    try:
        with pytest.raises(KeyboardInterrupt):
            run_tasks(Recording(), [(0, _square, (0,))] + [(k, _wait, (k,)) for k in (1, 2, 3)],
                      stop)
        assert len(submitted) == 4 and submitted[0].status == "finished"
        assert [f.status for f in submitted[1:]] == ["cancelled"] * 3
    finally:
        _RELEASE.set()


def _slow(x: int) -> int:
    time.sleep(0.2)
    return x


def test_lost_workers_are_reported_and_losing_all_fails_within_the_timeout():
    """A worker that leaves is one line and its tasks run on the other; when the last one
    leaves, the run stops within the timeout (plus a look at the cluster), one line saying how
    many tasks finished, and the finished results were handed over."""
    pytest.importorskip("distributed")
    lines, got = [], {}
    with local_cluster(n_workers=2) as (cluster, client):
        first, second = sorted(client.nthreads())

        def lose_workers():
            time.sleep(0.3)
            cluster.scale(1)
            while len(client.nthreads()) > 1:
                time.sleep(0.05)
            time.sleep(0.6)
            cluster.scale(0)

        threading.Thread(target=lose_workers, daemon=True).start()
        start = time.monotonic()
        with pytest.raises(ValueError, match=r"^every Dask worker left the cluster and none "
                                             r"joined within 0.5 s: \d+ of 40 tasks finished; "
                                             r"finished seeds are kept$") as err:
            run_tasks(client, [(k, _slow, (k,)) for k in range(40)], got.__setitem__,
                      kept="finished seeds are kept", timeout=0.5, report=lines.append)
        waited = time.monotonic() - start
    assert got and all(got[k] == k for k in got) and f"{len(got)} of 40" in str(err.value)
    assert re.fullmatch(r"Dask worker tcp://127\.0\.0\.1:\d+ left the cluster \(1 left\); its "
                        r"unfinished tasks run again on the others", lines[0])
    assert re.fullmatch(r"Dask worker tcp://127\.0\.0\.1:\d+ left the cluster, the last one",
                        lines[1])
    assert lines[2].startswith("no Dask worker is left: waiting up to 0.5 s") and len(lines) == 3
    assert {lines[0].split()[2], lines[1].split()[2]} == {first, second}
    assert waited < 0.3 + 0.6 + 0.5 + 2.5  # the losses, the timeout, two looks and slack


def test_the_progress_bar_goes_to_stderr_and_is_silent_when_quiet(monkeypatch):
    err = io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    with progress_bar(3, "ABC cycles", "cycle") as bar:
        bar.update(3)
    assert "ABC cycles" in err.getvalue() and "3/3" in err.getvalue()
    err.truncate(0)
    err.seek(0)
    with progress_bar(3, "ABC cycles", "cycle", quiet=True) as bar:
        bar.update(2)
        bar.set_postfix_str("best 0.5")
    assert err.getvalue() == ""
