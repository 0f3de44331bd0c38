"""Seeds on a Dask LocalCluster (loopback only): the same files as local runs, resume, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

from model.compute.compiled import CompileOptions
from model.workbench.outputs import verify_file_set
from model.parameters import Parameters
from tuning.job import run_into_folder
from tuning.results import MANIFEST_NAME, RESULT_NAME, read_result
from tuning.seeds.run import run_seeds, seed_status
from tuning.seeds.summary import SEEDS_MANIFEST_NAME, read_seeds
from tuning.settings import TuningSettings
from tests.cli import run_in_process
from tests.loopback import free_port, local_cluster
from tests.workers import tasks_in_this_process
from tuning.abc import main

distributed = pytest.importorskip("distributed")

SMALL = TuningSettings(n_food=2, cycles=1, periods=0.5)
SEEDS = (0, 2)


@pytest.fixture(scope="module")
def cluster():
    with local_cluster() as pair:
        yield pair


def _without_wall_time(path):
    data = json.loads(path.read_text())
    data.pop("wall_time_s")
    return data


@pytest.fixture(scope="module")
def runs(cluster, tmp_path_factory):
    base = tmp_path_factory.mktemp("dask")
    seen = []
    remote = run_seeds(base / "remote", SMALL, seeds=SEEDS, scheduler=cluster[1], command="t",
                       pdf=False, on_seed=lambda s, how: seen.append((s, how)))
    with tasks_in_this_process():        # seeds in workers equal single runs: test_seeds.py
        local = run_seeds(base / "local", SMALL, seeds=SEEDS, processes=2, command="t",
                          pdf=False)
    return base, remote, local, seen


def test_each_seed_on_the_cluster_equals_the_local_run(runs):
    base, remote, local, seen = runs
    assert sorted(seen) == [(0, "ran"), (2, "ran")] and remote.ran == SEEDS
    for s in SEEDS:
        r, l = base / "remote" / f"seed_{s}", base / "local" / f"seed_{s}"
        verify_file_set(r, MANIFEST_NAME)
        assert _without_wall_time(r / RESULT_NAME) == _without_wall_time(l / RESULT_NAME)
        a, b = read_result(r / RESULT_NAME), read_result(l / RESULT_NAME)
        assert np.array_equal(a.centres, b.centres) and a.stats == b.stats
        assert (r / "centres.csv").read_bytes() == (l / "centres.csv").read_bytes()
        ca, cb = (json.loads((f / "checkpoint.json").read_text()) for f in (r, l))
        assert {k: v for k, v in ca.items() if k not in ("elapsed", "sha256")} == \
            {k: v for k, v in cb.items() if k not in ("elapsed", "sha256")}
        assert sorted(p.name for p in r.iterdir()) == sorted(p.name for p in l.iterdir())
        assert seed_status(r, SMALL, Parameters(), s) == "finished"


def test_the_cluster_summary_is_the_local_one(runs):
    base, remote, local, _ = runs
    verify_file_set(base / "remote", SEEDS_MANIFEST_NAME)
    a, b = read_seeds(base / "remote"), read_seeds(base / "local")
    assert a.seeds == b.seeds == SEEDS
    for key in ("outputs", "rest_offset", "centres", "paper_table3_in_this_loop", "settings"):
        assert json.dumps(a.summary[key], sort_keys=True) == \
            json.dumps(b.summary[key], sort_keys=True), key


def test_the_seed_on_the_cluster_equals_a_single_seed_run(runs, tmp_path, short_loop):
    base = runs[0]
    run_into_folder(tmp_path / "one", TuningSettings(n_food=2, cycles=1, periods=0.5, seed=2),
                    workers=1, pdf=False, loop=short_loop)
    a, b = read_result(base / "remote" / "seed_2" / RESULT_NAME), read_result(tmp_path / "one"
                                                                              / RESULT_NAME)
    assert np.array_equal(a.centres, b.centres) and a.improvement == b.improvement


def test_resume_keeps_finished_seeds_and_continues_a_checkpoint_on_the_cluster(cluster, runs,
                                                                             tmp_path):
    import shutil
    base = runs[0]
    out = tmp_path / "resumed"
    shutil.copytree(base / "remote", out)
    (out / "seed_2" / MANIFEST_NAME).unlink()  # seed 2: only its checkpoint counts now
    seen = []
    run = run_seeds(out, SMALL, seeds=(0, 2, 3), scheduler=cluster[1], resume=True, pdf=False,
                    command="t", on_seed=lambda s, how: seen.append((s, how)))
    assert run.kept == (0,) and run.ran == (2, 3)
    assert sorted(seen) == [(0, "kept"), (2, "ran"), (3, "ran")]
    assert (out / "seed_0" / RESULT_NAME).read_bytes() == \
        (base / "remote" / "seed_0" / RESULT_NAME).read_bytes()
    got, ref = json.loads((out / "seed_2" / RESULT_NAME).read_text()), \
        json.loads((base / "remote" / "seed_2" / RESULT_NAME).read_text())
    assert got["centres_table3_layout"] == ref["centres_table3_layout"]
    assert got["wall_time_s"]["processes"] == ref["wall_time_s"]["processes"] + 1  # continued
    assert read_seeds(out).seeds == (0, 2, 3)


def test_an_unreachable_scheduler_is_one_error_naming_it_and_writes_nothing(tmp_path):
    port = free_port()
    with pytest.raises(ValueError, match=rf"no Dask scheduler at tcp://127.0.0.1:{port}: "
                                         "connection refused"):
        run_seeds(tmp_path / "out", SMALL, seeds=(0,), scheduler=f"127.0.0.1:{port}")
    assert not (tmp_path / "out").exists()


def test_the_cli_with_an_unreachable_scheduler_exits_2_in_one_line(tmp_path, capsys):
    port = free_port()
    res = run_in_process(main, ["--seeds", "0-1", "--scheduler", f"tcp://127.0.0.1:{port}",
                                "--scheduler-timeout", "1", "--quiet",
                                "--out", str(tmp_path / "out")], capsys)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert res.stderr.strip() == (f"error: no Dask scheduler at tcp://127.0.0.1:{port}: "
                                  "connection refused")
    assert not (tmp_path / "out").exists()


def test_scheduler_without_seeds_is_refused(tmp_path, capsys):
    res = run_in_process(main, ["--scheduler", "127.0.0.1:1", "--quiet",
                                "--out", str(tmp_path / "out")], capsys)
    assert res.returncode == 2 and "give --seeds too" in res.stderr
    assert "Traceback" not in res.stderr and not (tmp_path / "out").exists()


def test_a_worker_that_cannot_compile_is_named_and_nothing_is_written(cluster, tmp_path):
    no_cc = CompileOptions(compiler="abcf-no-such-compiler")
    with pytest.raises(ValueError) as info:
        run_seeds(tmp_path / "out", SMALL, seeds=(0, 1), scheduler=cluster[1], compile=no_cc)
    message = str(info.value)
    assert "\n" not in message and "Dask worker tcp://127.0.0.1:" in message
    assert "cannot compile" in message and "abcf-no-such-compiler" in message
    assert not (tmp_path / "out").exists()


def test_a_failed_task_is_one_line_naming_the_seed_and_keeps_finished_ones(cluster, tmp_path,
                                                                          monkeypatch):
    import tuning.distributed as td
    real = td.seed_task

    def dies_on_seed_1(settings, *args, **kw):
        if settings.seed == 1:
            raise RuntimeError("worker tcp://127.0.0.1:1 died")  # as a task a worker lost
        return real(settings, *args, **kw)

    monkeypatch.setattr(td, "seed_task", dies_on_seed_1)
    with pytest.raises(ValueError, match=r"^seed 1: the run on the Dask cluster failed "
                                         r"\(RuntimeError: worker tcp://127.0.0.1:1 died\); "
                                         r"finished seeds are kept: continue with resume=True$"):
        run_seeds(tmp_path / "out", SMALL, seeds=(0, 1), scheduler=cluster[1], pdf=False)
    assert not (tmp_path / "out" / SEEDS_MANIFEST_NAME).exists()
    assert not (tmp_path / "out" / "seed_1").exists()


def test_the_cli_runs_seeds_on_a_scheduler_on_loopback(cluster, runs, tmp_path, capsys):
    from dataclasses import replace

    from tuning.abc import build_parser, settings_from_args
    address = cluster[0].scheduler_address
    assert address.startswith("tcp://127.0.0.1:")
    out = tmp_path / "cli"
    options = ["--food-sources", "2", "--cycles", "1", "--horizon", "0.5", "--no-pdf",
               "--quiet", "--out", str(out)]
    res = run_in_process(main, ["--seeds", "0,2", "--scheduler", address, *options], capsys)
    assert res.returncode == 0, res.stderr
    settings = settings_from_args(build_parser().parse_args(options))
    for s in SEEDS:
        run_into_folder(tmp_path / f"local_{s}", replace(settings, seed=s), workers=1, pdf=False)
        a = read_result(out / f"seed_{s}" / RESULT_NAME)
        b = read_result(tmp_path / f"local_{s}" / RESULT_NAME)
        assert np.array_equal(a.centres, b.centres) and a.improvement == b.improvement
    verify_file_set(out, SEEDS_MANIFEST_NAME)
