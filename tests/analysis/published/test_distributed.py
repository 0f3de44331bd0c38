"""The experiments on a Dask cluster (loopback, in-process workers): each runs as one task,
after those it reads, and gives the summaries a local run gives."""

from __future__ import annotations

import json
import pytest

from analysis.published import experiments, summaries
from analysis.published.experiments import Experiment
from analysis.published.run import ExperimentFailed, regenerate
from tests.loopback import local_cluster

pytest.importorskip("distributed")

@pytest.fixture
def toy(monkeypatch, tmp_path):
    """Two experiments whose commands write a file each (``python -m json.tool``), the
    second reading the first's folder, and a summariser that reads the files."""
    source = tmp_path / "in.json"
    source.write_text('{"value": 7}')
    first = Experiment("first", "writes a file", (("json.tool", str(source), "{out}/a.json"),),
                       "toy")
    second = Experiment("second", "reads the first's folder",
                        (("json.tool", "{first}/a.json", "{out}/b.json"),), "toy", ("first",))
    broken = Experiment("broken", "fails", (("json.tool", str(tmp_path / "missing.json")),),
                        "toy")

    def toy_summary(folder, quick):
        name = "b.json" if (folder / "b.json").exists() else "a.json"
        return {"results": json.loads((folder / name).read_text()), "machine": {}}

    monkeypatch.setattr(experiments, "EXPERIMENTS", (first, second, broken))
    monkeypatch.setitem(summaries.SUMMARISERS, "toy", toy_summary)
    return tmp_path

def test_the_experiments_run_here_and_on_the_cluster_alike(toy):
    here = regenerate(["second"], cache=toy / "here")
    with local_cluster() as (_, client):
        there = regenerate(["second"], cache=toy / "there", scheduler=client)
    assert [n for n in there] == ["first", "second"]
    assert {n: s["results"] for n, s in there.items()} == {n: s["results"] for n, s in
                                                           here.items()} == {
        "first": {"value": 7}, "second": {"value": 7}}
    assert there["second"]["commands"][0].startswith("python -m json.tool reports/published/first")

def test_a_failing_command_names_the_experiment_and_the_command(toy):
    with pytest.raises(ExperimentFailed, match=r"python -m json.tool .*missing.json failed"):
        regenerate(["broken"], cache=toy / "here")
    with local_cluster() as (_, client):
        with pytest.raises(ValueError, match=r"^experiment broken: python -m json.tool .*"
                                             r"missing.json failed \(exit code 2\)"):
            regenerate(["broken"], cache=toy / "there", scheduler=client)
