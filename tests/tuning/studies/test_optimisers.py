"""tuning.optimisers on a Dask LocalCluster (loopback only): the same study as the local run."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from model.compute.compiled import CompileOptions
from model.workbench.outputs import verify_file_set
from model.workbench.signals import Terminated
from tests.cli import run_in_process
from tuning.studies.optimisers import run_study, study_files
from tuning.optimisers.cli import main as study_main
from tuning.settings import TuningSettings
from tuning.studies.optimisers import run_study, study_files
from tests.loopback import free_port, local_cluster

distributed = pytest.importorskip("distributed")

SMALL = TuningSettings(n_food=2, cycles=1, periods=0.5, structure="antisymmetric",
                       symmetric=True)
SEEDS = (0, 3)
NAMES = ("abc", "pso", "de", "cmaes", "random")


@pytest.fixture(scope="module")
def cluster():
    with local_cluster() as pair:
        yield pair


def _without_wall_times(files):
    doc = json.loads(files["optimisers.json"])
    doc.pop("wall_time_s")
    for r in doc["runs"]:
        r.pop("wall_time_s")
    for o in doc["summary"]["optimisers"].values():
        o.pop("wall_time_s")
    return doc


def test_the_cluster_study_equals_the_local_one(cluster):
    seen = []
    remote = run_study(SMALL, SEEDS, NAMES, scheduler=cluster[1],
                       progress=lambda n, s: seen.append((n, s)))
    local = run_study(SMALL, SEEDS, NAMES, workers=2)
    assert sorted(seen) == sorted((n, s) for n in NAMES for s in SEEDS)
    assert [(r.optimiser, r.seed) for r in remote.runs] == \
        [(r.optimiser, r.seed) for r in local.runs] == [(n, s) for n in NAMES for s in SEEDS]
    for a, b in zip(remote.runs, local.runs):
        np.testing.assert_array_equal(a.curve, b.curve)  # to the last bit
        assert (a.final_together, a.simulations, a.restarts) == \
            (b.final_together, b.simulations, b.restarts)
    # different seeds gave different runs (the comparison is not vacuous)
    assert not np.array_equal(remote.runs[0].curve, remote.runs[1].curve)
    fa, _ = study_files(remote)
    fb, _ = study_files(local)
    assert _without_wall_times(fa) == _without_wall_times(fb)
    assert fa["optimisers.csv"] == fb["optimisers.csv"]


def test_the_command_on_the_cluster_with_a_kernel(cluster, tmp_path):
    address = cluster[0].scheduler_address
    assert address.startswith("tcp://127.0.0.1:")
    common = ["--seeds", "1", "--optimisers", "abc,random", "--food-sources", "2", "--cycles",
              "1", "--horizon", "1.5", "--quiet"]
    assert study_main([*common, "--scheduler", address, "--kernel", "scalar",
                       "--out", str(tmp_path / "remote")]) == 0
    assert study_main([*common, "--kernel", "auto", "--workers", "1",
                       "--out", str(tmp_path / "local")]) == 0
    verify_file_set(tmp_path / "remote", "optimisers_manifest.json")
    a, b = ({"optimisers.json": (tmp_path / f / "optimisers.json").read_bytes()}
            for f in ("remote", "local"))
    assert _without_wall_times(a) == _without_wall_times(b)


def test_the_kernel_reaches_the_loop(monkeypatch):
    import tuning.studies.optimisers as study
    from model.compute.kernel_option import kernel_compile_options
    from tuning.optimisers.cli import build_parser
    got = []
    real = study.make_loop
    monkeypatch.setattr(study, "make_loop",
                        lambda *a, **k: (got.append(k.get("compile")), real(*a, **k))[1])
    args = build_parser().parse_args(["--kernel", "scalar"])
    assert kernel_compile_options(args) == CompileOptions(kernel="scalar")
    run_study(replace(SMALL, cycles=0), (0,), ("random",), workers=1,
              compile=kernel_compile_options(args))
    assert got == [CompileOptions(kernel="scalar")]


def test_no_scheduler_is_one_line(tmp_path, capsys):
    from tuning.optimisers.cli import main
    port = free_port()
    res = run_in_process(main, ["--quick", "--quiet", "--scheduler", f"tcp://127.0.0.1:{port}",
                                "--scheduler-timeout", "1", "--out", str(tmp_path / "o")],
                         capsys)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert f"no Dask scheduler at tcp://127.0.0.1:{port}: connection refused" in res.stderr
    assert not (tmp_path / "o" / "optimisers.json").exists()


@pytest.mark.parametrize("exc, code, name", [(KeyboardInterrupt, 130, "SIGINT"),
                                             (Terminated, 143, "SIGTERM")])
def test_an_interrupted_study_says_to_rerun_and_writes_nothing(exc, code, name, tmp_path,
                                                                capsys, monkeypatch):
    def interrupted(*args, **kwargs):
        raise exc()
    monkeypatch.setattr("tuning.optimisers.cli.run_study", interrupted)
    res = run_in_process(study_main, ["--quick", "--quiet", "--out", str(tmp_path / "o")], capsys)
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert res.returncode == code and len(lines) == 1, res
    assert lines[0].startswith(f"interrupted ({name}): nothing was written") and \
        lines[0].endswith("; rerun"), lines
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == [".lock"]


def test_worker_processes_give_the_local_study():
    """Across processes (settings, parameters and runs pickled), one worker."""
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address="127.0.0.1:0") as c, \
            distributed.Client(c) as client:
        remote = run_study(SMALL, (5,), ("abc", "de"), scheduler=client)
    local = run_study(SMALL, (5,), ("abc", "de"), workers=1)
    fa, _ = study_files(remote)
    fb, _ = study_files(local)
    assert _without_wall_times(fa) == _without_wall_times(fb)


def test_a_study_of_an_optimiser_or_seed_given_twice_is_refused_before_any_run():
    from tuning.studies.optimisers import check_study
    check_study(("abc", "pso"), (0, 1))
    for optimisers, seeds, message in (
            (("abc", "abc"), (0,), "^optimisers gives 'abc' twice; give each once"),
            (("abc", "nope"), (0,), "^optimisers must be one of"),
            ((), (0,), "^optimisers is empty"),
            (("abc",), (3, 3), "^seeds gives 3 twice")):
        with pytest.raises(ValueError, match=message):
            run_study(None, seeds, optimisers)  # refused before the loop is built
