"""analysis.sensitivity on a Dask LocalCluster (loopback only): the same jobs as local runs."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from analysis.sensitivity.run import run_jobs
from analysis.sensitivity.study import Budget, plan_jobs
from model.workbench.outputs import verify_file_set
from tests.cli import run_in_process
from tuning.results import MANIFEST_NAME
from tests.loopback import free_port, local_cluster
from tests.workers import tasks_in_this_process

distributed = pytest.importorskip("distributed")

TINY = Budget(cycles=1, food_sources=2, horizon=1.5)


@pytest.fixture(scope="module")
def cluster():
    with local_cluster() as pair:
        yield pair


def _without_wall_time(path: Path) -> dict:
    data = json.loads(path.read_text())
    data.pop("wall_time_s")
    return data


def test_the_jobs_on_the_cluster_equal_the_local_runs(cluster, tmp_path):
    jobs = plan_jobs(["mu"], {"mu": (10.0, 20.0)}, [1], ["abcf", "lqr"], TINY)
    bad = replace(jobs[0], value=-5.0, overrides=(("mu", -5.0),), key="bad")
    jobs.append(bad)
    seen = []
    remote = run_jobs(jobs, tmp_path / "remote", scheduler=cluster[1], kernel="scalar",
                      progress=lambda d, t: seen.append((d, t)))
    with tasks_in_this_process():        # local runs equal across processes: test_sensitivity.py
        local = run_jobs(jobs, tmp_path / "local", workers=2)
    # (repr: a failed outcome's NaN objective, unpickled from a worker, is not == itself)
    assert repr(sorted(remote.items())) == repr(sorted(local.items()))
    assert len(remote) == 5                           # mu = 20 is the nominal: 4 + the bad one
    assert remote["bad"].status == "failed" and "mu" in remote["bad"].error
    assert sum(o.status == "ok" for o in remote.values()) == 4
    assert seen[0] == (0, 5) and seen[-1] == (5, 5)
    for key in remote:
        if key == "bad":
            continue
        r, l = tmp_path / "remote" / key, tmp_path / "local" / key
        verify_file_set(r, MANIFEST_NAME)
        names = [sorted(p.name for p in f.iterdir() if not p.name.startswith(".")) for f in (r, l)]
        assert names[0] == names[1] and "checkpoint.json" in names[0]
        a, b = _without_wall_time(r / "abc_result.json"), _without_wall_time(l / "abc_result.json")
        # the same command but for the kernel (scalar there, auto here: the same numbers)
        assert a.pop("command").replace("--kernel scalar", "--kernel auto") == b.pop("command")
        assert a == b
        if (l / "centres.csv").exists():                       # ABCF runs
            assert (r / "centres.csv").read_bytes() == (l / "centres.csv").read_bytes()
        ca, cb = (json.loads((f / "checkpoint.json").read_text()) for f in (r, l))
        assert {k: v for k, v in ca.items() if k not in ("elapsed", "sha256")} == \
            {k: v for k, v in cb.items() if k not in ("elapsed", "sha256")}
    # finished jobs are read back, not rerun (neither locally nor on the cluster)
    stamps = {p: p.stat().st_mtime_ns for p in (tmp_path / "remote").glob("*/abc_result.json")}
    again = run_jobs(jobs[:-1], tmp_path / "remote", scheduler=cluster[1])
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps
    assert all(repr(again[k]) == repr(remote[k]) for k in again)


def test_the_kernel_is_in_the_command_not_in_the_key():
    jobs = plan_jobs(["mu"], {"mu": (10.0,)}, [0], ["abcf"], TINY, code="c", versions={})
    cmd = jobs[0].command(resume=True, kernel="simd").split()
    assert cmd[cmd.index("--kernel") + 1] == "simd" and cmd[-1] == "--resume"
    assert cmd[cmd.index("--out") + 1] == jobs[0].key       # relative: the same everywhere
    assert plan_jobs(["mu"], {"mu": (10.0,)}, [0], ["abcf"], TINY, code="c",
                     versions={})[0].key == jobs[0].key


@pytest.fixture
def cli(capsys, monkeypatch, tmp_path):
    """``cli(*args)``: ``python -m analysis.sensitivity ARGS`` in this process, in ``tmp_path``."""
    from analysis.sensitivity.cli import main
    monkeypatch.chdir(tmp_path)
    return lambda *args: run_in_process(main, args, capsys)


def test_the_command_on_the_cluster(cli, cluster, tmp_path):
    address = cluster[0].scheduler_address
    assert address.startswith("tcp://127.0.0.1:")
    res = cli("--parameters", "mu", "--factors", "0.5", "--seeds", "0", "--controllers",
               "abcf", "--cycles", "1", "--food-sources", "2", "--quiet", "--no-pdf",
               "--kernel", "scalar", "--scheduler", address, "--out", str(tmp_path / "out"))
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "out" / "sensitivity.json").read_text())
    assert [j["status"] for j in data["jobs"]] == ["ok"]
    (job,) = (tmp_path / "out" / "jobs").iterdir()
    command = json.loads((job / "abc_result.json").read_text())["command"]
    assert "--kernel scalar" in command and f"--out {job.name}" in command


def test_no_scheduler_is_one_line(cli, tmp_path):
    port = free_port()
    res = cli("--quick", "--quiet", "--scheduler", f"tcp://127.0.0.1:{port}",
               "--scheduler-timeout", "1", "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert res.stderr.strip() == \
        f"error: no Dask scheduler at tcp://127.0.0.1:{port}: connection refused"
    assert not (tmp_path / "o" / "jobs").exists()
