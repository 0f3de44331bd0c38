"""Tests of ``python -m analysis.sweeps`` (analysis.sweeps.cli)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from analysis import sweeps as sw
from analysis.sweeps import cli
from analysis.sweeps import SweepSettings
from model.workbench.cli import run_main

ROOT = Path(__file__).resolve().parents[3]


def test_cli_errors_are_one_line_and_exit_2(capsys):
    for argv, text in ((["--sweeps", "fig13e"], "unknown sweep 'fig13e'"),
                       (["--sweeps", "fig13a", "--amplitudes", "0.1", "0.1"], "empty range"),
                       (["--abc", "/nonexistent/abc_result.json"], "does not exist")):
        assert run_main(cli.main, argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("error: ") and text in err[0], err


def test_cli_writes_json_csv_pdf(tmp_path, capsys):
    out = tmp_path / "out"
    assert cli.main(["--quick", "--sweeps", "fig13a,friction", "--contenders", "passive",
                    "--duration", "2", "--out", str(out), "--quiet"]) == 0
    assert "Table 3" not in capsys.readouterr().err  # no ABCF, no note
    data = json.loads((out / "sweeps.json").read_text())
    assert set(data["sweeps"]) == {"fig13a", "friction"}
    assert data["sweeps"]["fig13a"]["values"] == pytest.approx([0.01, 0.055, 0.1])
    assert data["settings"]["duration"] == 2.0 and data["point5"] == "seat"
    assert data["command"].startswith("python -m analysis.sweeps --quick")
    assert (out / "sweeps.pdf").read_bytes()[:4] == b"%PDF"
    assert len((out / "sweeps.csv").read_text().splitlines()) == 1 + 3 + 3
    assert list((out / "cache").glob("*.json"))


def test_parser_defaults_come_from_the_settings():
    d = SweepSettings()
    args = cli.build_parser().parse_args([])
    assert (args.points, args.uncertainty_points, args.monte_carlo, args.duration) == \
        (d.points, d.uncertainty_points, d.monte_carlo, d.duration)
    assert tuple(args.amplitudes) == d.amplitude_range and tuple(args.mu) == d.mu_range
    assert cli.settings_from_args(args, []) == d
    argv = ["--quick", "--points", "5"]
    q = cli.settings_from_args(cli.build_parser().parse_args(argv), argv)
    assert q == SweepSettings.quick(points=5)


def test_python_dash_m_runs_the_package():
    """``python -m analysis.sweeps --help`` is the package's __main__."""
    run = subprocess.run([sys.executable, "-m", "analysis.sweeps", "--help"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("usage: python -m analysis.sweeps")
    assert "--scheduler ADDRESS" in run.stdout and "vehicle parameters:" in run.stdout


def test_kernel_option_gives_the_same_sweep_to_the_bit(tmp_path):
    """``--kernel scalar`` and ``--kernel auto`` (SIMD where the CPU has it) agree exactly."""
    import json

    from analysis.sweeps.cli import main
    base = ["--quick", "--sweeps", "fig13a", "--contenders", "passive,abcf", "--quiet",
            "--no-cache"]
    out = {}
    for kernel in ("scalar", "auto"):
        assert main(base + ["--kernel", kernel, "--out", str(tmp_path / kernel)]) == 0
        out[kernel] = json.loads((tmp_path / kernel / "sweeps.json").read_text())["sweeps"]
    assert out["scalar"]["fig13a"]["J"] == out["auto"]["fig13a"]["J"]
