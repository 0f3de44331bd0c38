"""analysis.sensitivity: the jobs, their statistics, the files, the command line."""

import json
from dataclasses import replace

import numpy as np
import pytest

from analysis.sensitivity.cli import parse_values
from model.workbench.cli import parse_seeds
from analysis.sensitivity.run import run_jobs
from analysis.sensitivity.outcomes import Outcome, run_study_job
from analysis.sensitivity.study import PARAMETERS, Budget, Job, job_key, plan_jobs
from analysis.sensitivity.summary import summarise
from model.workbench.outputs import verify_file_set
from tests.cli import run_in_process, signal_when
from tuning.results import MANIFEST_NAME
from tuning.settings import TuningSettings

TINY = ["--cycles", "1", "--food-sources", "2", "--quiet"]
SMALL = Budget(cycles=1, food_sources=2)


def test_seeds_are_ranges_and_lists():
    assert parse_seeds("0-4") == (0, 1, 2, 3, 4)
    assert parse_seeds("0,2,7") == (0, 2, 7)
    assert parse_seeds("0-2,5,1") == (0, 1, 2, 5)
    for bad in ("", "a", "3-1", "-1", "0-50000", "1.5"):
        with pytest.raises(ValueError, match="--seeds"):
            parse_seeds(bad)


def test_values_name_a_setting_and_are_positive():
    assert parse_values(["mu=5,10"]) == {"mu": (5.0, 10.0)}
    for bad in (["nope=1"], ["mu"], ["mu=-1"], ["mu=nan"], ["mu=x"]):
        with pytest.raises(ValueError, match="--values"):
            parse_values(bad)


def test_the_nominal_run_is_shared_and_lqr_ignores_the_fuzzy_gains():
    values = {p: PARAMETERS[p].values((0.5, 1.0)) for p in ("g_e", "mu")}
    jobs = plan_jobs(["g_e", "mu"], values, [0], ["abcf", "lqr"], code="c", versions={})
    nominal = {j.key for j in jobs if j.value == PARAMETERS[j.parameter].nominal
               and j.controller == "abcf"}
    assert len(nominal) == 1                                   # g_e = 50 and mu = 20: one run
    lqr_ge = {j.key for j in jobs if j.controller == "lqr" and j.parameter == "g_e"}
    assert len(lqr_ge) == 1                                    # g_e does not apply to the LQR
    assert len({j.key for j in jobs}) == 5                     # abcf: 3, lqr: nominal + mu/2
    s = TuningSettings.main_job()
    keys = {job_key(s, {}, "c", {}), job_key(s, {}, "d", {}), job_key(s, {"mu": 10.0}, "c", {}),
            job_key(replace(s, seed=1), {}, "c", {}), job_key(s, {}, "c", {"numpy": "2"})}
    assert len(keys) == 5                      # settings, overrides, code and versions all count
    assert job_key(s, {}, "c", {}) == job_key(TuningSettings.main_job(), {}, "c", {})


def test_each_job_has_the_settings_of_the_tuning_abc_command_it_records():
    """The job's settings and parameters are those python -m tuning.abc makes of its
    arguments, so the study tunes what the subprocesses it replaced tuned, to the last bit."""
    from model.options import parameters_from_args
    from tuning.abc import build_parser, settings_from_args
    values = {p: PARAMETERS[p].values((0.5, 1.0, 4.0)) for p in PARAMETERS}
    jobs = plan_jobs(list(PARAMETERS), values, [0, 3], budget=Budget(5, 3, 1.5), code="c",
                     versions={})
    assert len({j.key for j in jobs}) == 2 * ((1 + 6 * 2) + (1 + 4 * 2))   # nominals shared
    parser = build_parser()
    for job in jobs:
        args = parser.parse_args([*job.arguments, "--out", "x"])
        settings = settings_from_args(args)
        assert settings == job.settings, job.arguments
        assert json.dumps(settings.to_dict()) == json.dumps(job.settings.to_dict())
        assert parameters_from_args(args).to_flat() == job.parameters().to_flat()
    bound = next(j for j in jobs if j.parameter == "bound" and j.value == 2000.0
                 and j.controller == "lqr")
    assert bound.settings.lqr.force_bound == 2000.0 and bound.overrides == ()
    mu = next(j for j in jobs if j.parameter == "mu" and j.value == 10.0)
    assert mu.overrides == (("mu", 10.0),) and mu.parameters().hydraulics.mu == 10.0


def _outcome(objective, z1):
    return Outcome("ok", {"z_s1": z1}, objective)


def test_summary_statistics_are_those_of_the_seeds():
    jobs = [Job(c, "mu", 10.0, s, TuningSettings(), (), (), f"{c}{s}")
            for c in ("abcf", "lqr") for s in (0, 1, 2)]
    a, b = [10.0, 20.0, 60.0], [30.0, 31.0, 32.0]
    outcomes = {f"abcf{s}": _outcome(a[s], 2 * a[s]) for s in range(3)}
    outcomes.update({f"lqr{s}": _outcome(b[s], b[s]) for s in range(3)})
    summary = summarise(jobs, outcomes)
    row = next(r for r in summary.rows if r["controller"] == "abcf")
    assert row["objective"]["mean"] == pytest.approx(np.mean(a))
    assert row["objective"]["std"] == pytest.approx(np.std(a, ddof=1))
    assert (row["objective"]["min"], row["objective"]["max"]) == (10.0, 60.0)
    assert row["z_s1"]["mean"] == pytest.approx(2 * np.mean(a))
    (verdict,) = summary.verdicts
    assert verdict["difference"] == pytest.approx(np.mean(a) - np.mean(b))
    assert verdict["winner"] == "tie"                          # 0 pp apart, std 26 pp
    outcomes["abcf2"] = Outcome("failed", error="boom")
    summary = summarise(jobs, outcomes)
    row = next(r for r in summary.rows if r["controller"] == "abcf")
    assert row["failed"] == {"2": "boom"} and row["objective"]["mean"] == 15.0
    assert summary.verdicts[0]["winner"] == "lqr"              # 15 against 31, std 7 and 1


def _bad_job(good: Job) -> Job:
    return replace(good, value=-5.0, overrides=(("mu", -5.0),), key="bad")


def test_one_job_runs_in_this_process_and_a_bad_value_is_its_outcome(tmp_path):
    (good,) = plan_jobs(["mu"], {"mu": (10.0,)}, [0], ["abcf"], SMALL)
    got = run_study_job(good, tmp_path / good.key)
    assert got.status == "ok" and np.isfinite(got.objective)
    verify_file_set(tmp_path / good.key, MANIFEST_NAME)
    record = json.loads((tmp_path / good.key / "abc_result.json").read_text())
    assert record["command"] == good.command() and record["parameters"]["mu"] == 10.0
    assert record["settings"] == json.loads(json.dumps(good.settings.to_dict()))
    assert not (tmp_path / good.key / "abc_report.pdf").exists()
    bad = run_study_job(_bad_job(good), tmp_path / "bad")
    assert bad.status == "failed" and "mu" in bad.error and "\n" not in bad.error


def test_a_job_that_fails_is_an_outcome_and_the_others_run(tmp_path):
    good, lqr = plan_jobs(["mu"], {"mu": (20.0,)}, [0], ["abcf", "lqr"], SMALL)
    seen = []
    out = run_jobs([good, _bad_job(good), lqr], tmp_path, workers=2,
                   progress=lambda d, t: seen.append((d, t)))
    assert out["bad"].status == "failed" and "mu" in out["bad"].error
    for job in (good, lqr):                                   # the LQR result is read too
        assert out[job.key].status == "ok" and np.isfinite(out[job.key].objective)
        assert set(out[job.key].reduction) == {"z_s1", "z_s2", "z_s3", "z_s4", "z_us5"}
    assert seen[0] == (0, 3) and seen[-1] == (3, 3)
    again = run_jobs([good], tmp_path)                          # read back, not rerun
    assert again[good.key] == out[good.key]


def test_a_run_without_a_finite_cost_is_its_own_outcome(tmp_path, monkeypatch):
    """A job whose colony never got a finite cost writes its result set saying so; the
    study reads it back as that outcome, not as a failure (and never reruns it)."""
    from tuning import job as tuning_job
    from tuning.settings import STATUS_NO_FINITE_COST
    (good,) = plan_jobs(["mu"], {"mu": (10.0,)}, [0], ["abcf"], SMALL)
    real = tuning_job.tune

    def hopeless(*args, **kwargs):
        return replace(real(*args, **kwargs), status=STATUS_NO_FINITE_COST)
    monkeypatch.setattr(tuning_job, "tune", hopeless)
    got = run_study_job(good, tmp_path / good.key)
    assert got.status == STATUS_NO_FINITE_COST and got.error.startswith("no finite cost: ")
    monkeypatch.undo()
    stamp = (tmp_path / good.key / "abc_result.json").stat().st_mtime_ns
    assert run_jobs([good], tmp_path)[good.key] == got
    assert (tmp_path / good.key / "abc_result.json").stat().st_mtime_ns == stamp
    summary = summarise([good], {good.key: got})
    assert summary.rows[0]["failed"] == {"0": got.error}


@pytest.fixture
def cli(capsys, monkeypatch, tmp_path):
    """``cli(*args)``: ``python -m analysis.sensitivity ARGS`` in this process, in ``tmp_path``."""
    from analysis.sensitivity.cli import main
    monkeypatch.chdir(tmp_path)
    return lambda *args: run_in_process(main, args, capsys)


def test_the_command_writes_a_result_set_and_resumes_from_its_jobs(cli, tmp_path):
    args = ["--parameters", "mu", "--factors", "0.5,1", "--seeds", "0", "--controllers", "abcf",
            *TINY, "--out", str(tmp_path / "out")]
    res = cli(*args)
    assert res.returncode == 0, res.stderr
    manifest = verify_file_set(tmp_path / "out", "sensitivity.manifest.json")
    assert set(manifest["files"]) == {"sensitivity.json", "sensitivity.csv", "sensitivity.mat",
                                      "sensitivity.pdf"}
    data = json.loads((tmp_path / "out" / "sensitivity.json").read_text())
    assert [r["value"] for r in data["rows"]] == [10.0, 20.0]
    assert all(j["status"] == "ok" for j in data["jobs"])
    jobs = sorted((tmp_path / "out" / "jobs").iterdir())
    stamps = [p.joinpath("abc_result.json").stat().st_mtime_ns for p in jobs]
    assert cli(*args).returncode == 0
    assert [p.joinpath("abc_result.json").stat().st_mtime_ns for p in jobs] == stamps


@pytest.mark.slow
def test_sigterm_checkpoints_the_running_jobs_and_the_same_command_resumes(cli, tmp_path):
    """SIGTERM once a job has written a checkpoint: the study stops (143) with the job's
    checkpoint kept and no result; the same command resumes it (a second process)."""
    out = tmp_path / "out"
    args = ["--parameters", "mu", "--factors", "1", "--seeds", "0", "--controllers", "abcf",
            "--cycles", "40", "--food-sources", "6", "--workers", "1", "--no-pdf", "--quiet",
            "--out", str(out)]
    code, err = signal_when("analysis.sensitivity", [*args],
                            lambda: list((out / "jobs").glob("*/checkpoint.json")))
    assert code == 143, err
    assert "interrupted (SIGTERM)" in err and "resume" in err and "Traceback" not in err
    (job,) = (out / "jobs").iterdir()
    assert (job / "checkpoint.json").is_file() and not (job / "abc_result.json").exists()
    assert not (out / "sensitivity.json").exists()
    res = cli(*args)
    assert res.returncode == 0, res.stderr
    record = json.loads((job / "abc_result.json").read_text())
    assert record["processes"] == 2 and record["command"].endswith(" --resume")
    assert [j["status"] for j in json.loads((out / "sensitivity.json").read_text())["jobs"]] \
        == ["ok"]


@pytest.mark.parametrize("args, words", [
    (["--parameters", "k_s1"], "--parameters"),
    (["--controllers", "pid"], "--controllers"),
    (["--factors", "0,1"], "--factors"),
    (["--seeds", "x"], "--seeds"),
    (["--bogus"], "unrecognized"),
])
def test_bad_options_are_one_line(cli, tmp_path, args, words):
    res = cli(*args, "--out", str(tmp_path / "o"))
    assert res.returncode == 2 and words in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_python_m_analysis_sensitivity_refuses_a_bad_option(tmp_path):
    """Smoke test of the entry point."""
    import os
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[3]
    res = subprocess.run([sys.executable, "-m", "analysis.sensitivity", "--bogus", "--out",
                          str(tmp_path / "o")], cwd=root, capture_output=True, text=True,
                         timeout=120, env={**os.environ, "PYTHONPATH": str(root)})
    assert res.returncode == 2 and "unrecognized arguments: --bogus" in res.stderr
    assert "Traceback" not in res.stderr


def test_a_budget_or_factors_the_tuning_refuses_are_refused_when_made():
    for kwargs, message in (({"food_sources": 1}, r"^food_sources must be an integer in \[2, "),
                            ({"cycles": -1}, "^cycles must be an integer"),
                            ({"horizon": 0.0}, "^horizon must be positive")):
        with pytest.raises(ValueError, match=message):
            Budget(**kwargs)
    with pytest.raises(ValueError, match=r"^factors gives 1\.0 twice"):
        PARAMETERS["mu"].values((1.0, 2.0, 1))
    with pytest.raises(ValueError, match=r"^values mu gives 10\.0 twice"):
        plan_jobs(["mu"], {"mu": (10.0, 10.0)}, (0,), ("abcf",), SMALL, code="x", versions={})
    for args, message in (((["mu", "mu"], {"mu": (10.0,)}, (0,), ("abcf",)), "^parameters gives"),
                          ((["mu"], {"mu": (10.0,)}, (0,), ("abcf", "abcf")), "^controllers gives"),
                          ((["mu"], {"mu": (10.0,)}, (1, 1), ("abcf",)), "^seeds gives 1 twice")):
        with pytest.raises(ValueError, match=message):
            plan_jobs(*args, SMALL, code="x", versions={})
