"""Seeds of tuning.pareto on a Dask LocalCluster (loopback only): the same fronts as local runs."""

import json

import numpy as np
import pytest

from tuning.pareto.run import CHECKPOINT_NAME, ParetoSettings, default_tuning, run_pareto
from tuning.pareto.distributed import run_seeds_distributed

distributed = pytest.importorskip("distributed")

RUNS = [ParetoSettings(budget=16, pop_size=8, seed=s, tuning=default_tuning("abcf", 0.5))
        for s in (0, 2)]


def test_each_seed_on_the_cluster_equals_the_local_run(tmp_path):
    seen = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as c, distributed.Client(c) as client:
        remote = run_seeds_distributed(client, RUNS, tmp_path, command="t",
                                       on_seed=lambda r: seen.append(r.settings.seed))
        again = run_seeds_distributed(client, RUNS, tmp_path, resume=True)
    assert sorted(seen) == [0, 2]
    for r, a, s in zip(remote, again, RUNS):
        local = run_pareto(s, workers=1)
        np.testing.assert_array_equal(r.X, local.X)
        np.testing.assert_array_equal(r.values, local.values)
        np.testing.assert_array_equal(r.front, local.front)
        np.testing.assert_array_equal(a.X, local.X)  # resumed from the written checkpoint
        assert a.counts["replayed_generations"] == 2
        folder = tmp_path / f"seed_{s.seed}"
        assert (folder / CHECKPOINT_NAME).is_file()
        doc = json.loads((folder / "pareto.json").read_text())
        assert doc["seed"] == s.seed and len(doc["front"]) == len(local.front)


def test_no_scheduler_is_one_line():
    with pytest.raises(ValueError, match="127.0.0.1"):
        run_seeds_distributed("tcp://127.0.0.1:9", RUNS, "/tmp/never", timeout=0.5)
