"""``python -m analysis.published``: its checks, in process."""

from __future__ import annotations

from analysis.published.cli import main
from tests.cli import run_in_process


def test_check_says_every_page_is_up_to_date(capsys):
    run = run_in_process(main, ["--check"], capsys)
    assert run.returncode == 0 and "every page is up to date" in run.stdout


def test_an_unknown_experiment_is_one_line_before_any_work(capsys):
    run = run_in_process(main, ["--only", "nope", "--quiet"], capsys)
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert run.returncode == 2 and len(lines) == 1, run.stderr
    assert lines[0].startswith("error: unknown experiment 'nope'")


def test_an_empty_cache_is_one_line_not_the_repository_itself(capsys):
    run = run_in_process(main, ["--cache", "", "--only", "diagrams", "--quiet"], capsys)
    assert run.returncode == 2 and run.stderr.startswith("error: --cache must not be empty: give "
                                                         "a folder (default "), run.stderr
    assert len(run.stderr.strip().splitlines()) == 1
