"""Tests of analysis.sweeps.distributed on a LocalCluster (loopback, in-process workers)."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from analysis.sweeps import SweepSettings, contender_specs, define_sweeps, run_sweeps


def test_dask_local_cluster_equals_local_run():
    distributed = pytest.importorskip("distributed")
    from analysis.sweeps.distributed import evaluate_on_cluster
    specs = define_sweeps(["fig13a", "fig13c", "damper"],
                          SweepSettings.quick(points=3, uncertainty_points=3, duration=2.0,
                                              training_periods=0.5))
    contenders = contender_specs(["passive", "abcf"])
    local = run_sweeps(specs, contenders)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = run_sweeps(specs, contenders, scheduler=client, workers=1)
        split = evaluate_on_cluster([(specs[0], contenders[1])], client, workers=1,
                                    points_per_task=1)[0]
    for s in specs:
        for c in local.contenders:
            a, b = local.costs[s.name][c], remote.costs[s.name][c]
            for k in ("ise", "peak", "pressure_ratio", "saturated_fraction", "diverged",
                      "relief_fraction", "stop_fraction", "airborne_fraction"):
                assert np.array_equal(getattr(a, k), getattr(b, k)), (s.name, c, k)
    assert np.array_equal(split.ise, local.costs["fig13a"]["ABCF"].ise)


def test_scheduler_without_distributed_gives_clear_error(monkeypatch):
    from analysis.sweeps.distributed import require_distributed
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(ValueError, match=r"pip install 'abcf-suspension\[dask\]'"):
        require_distributed()
