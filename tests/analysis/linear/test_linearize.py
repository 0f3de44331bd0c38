"""analysis.linearize: named python-control models, modes, files and the command line
(bad operating-point files refused in one line naming them, a result set written)."""

from __future__ import annotations

import importlib
import inspect
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import control
import numpy as np
import pytest
from scipy.io import loadmat

from analysis import linear as L
from analysis.linear import (linear_system, load_operating_point, modal_table, operating_point,
                             read_linear_system, write_linear_system)
from analysis.linearize import main
from model.workbench.cli import run_main
from model.dynamics import DISTURBANCE_NAMES, POSITION_NAMES, build_plant
from model.parameters import Parameters
from model.roads.profiles import bump_road
from model.roads.profile import time_grid
from model.workbench.outputs import verify_file_set
from tests.cli import one_error_line, run_in_process

ROOT = Path(__file__).resolve().parents[3]

P = Parameters()


@pytest.fixture(scope="module")
def passive_plant():
    return build_plant(active=False)


@pytest.fixture(scope="module")
def passive_sys(passive_plant):
    return linear_system(passive_plant)


@pytest.fixture(scope="module")
def passive_modes(passive_sys):
    return modal_table(passive_sys)


# --------------------------------------------------------------------------- the model
def _hand_derived_passive(p: Parameters):
    """M, C, K of the passive vehicle from the arms of docs/model.md (J = [1, a_i, p_i])."""
    v = p.vehicle
    Jb = np.column_stack([np.ones(5), v.roll_arms, v.pitch_arms])
    M = np.diag([v.M_s, v.J_x, v.J_y, *v.M_us])

    def assemble(s, t):
        X = np.zeros((8, 8))
        X[:3, :3] = Jb.T @ np.diag(s) @ Jb
        X[:3, 3:] = -Jb.T @ np.diag(s)
        X[3:, :3] = X[:3, 3:].T
        X[3:, 3:] = np.diag(np.asarray(s) + np.r_[t, 0.0])
        return X

    f = p.uncertainty
    return (M, assemble(np.array(v.c_s) * f.damper_factor, v.c_t),
            assemble(np.array(v.k_s) * f.spring_factor, v.k_t))


@pytest.mark.parametrize("overrides", [{}, {"k_s1": 25000.0, "c_s3": 900.0, "l_s": 0.5,
                                            "spring_factor": 1.2, "damper_factor": 0.7}])
def test_passive_A_equals_hand_derived_mck(passive_plant, overrides):
    p = P.with_overrides(overrides)
    sys = linear_system(passive_plant, p)
    M, C, K = _hand_derived_passive(p)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((8, 8)), np.eye(8)], [-Minv @ K, -Minv @ C]])
    np.testing.assert_allclose(sys.A, A, rtol=1e-12, atol=1e-12 * np.abs(A).max())
    # disturbances: tyre spring and damper on the wheels, torques on the body
    v = p.vehicle
    B = np.asarray(sys.B)
    for i in range(4):
        row = 8 + 3 + i
        assert B[row, i] == pytest.approx(v.k_t[i] / v.M_us[i], rel=1e-14)
        assert B[row, 4 + i] == pytest.approx(v.c_t[i] / v.M_us[i], rel=1e-14)
    assert B[9, 8] == pytest.approx(1 / v.J_x) and B[10, 9] == pytest.approx(1 / v.J_y)


def test_names_and_sizes():
    pas = linear_system(build_plant(active=False))
    assert pas.nstates == 16 and pas.ninputs == 10
    assert tuple(pas.state_labels[:8]) == POSITION_NAMES
    assert tuple(pas.input_labels) == DISTURBANCE_NAMES
    assert tuple(pas.output_labels) == build_plant(active=False).output_names
    act = linear_system(build_plant(active=True))
    assert act.nstates == 21 and act.ninputs == 15 and act.name == "active_force"
    assert act.state_labels[16:] == [f"p_L{i}" for i in range(1, 6)]
    assert act.input_labels[:5] == [f"F_d{i}" for i in range(1, 6)]
    lag = linear_system(build_plant(active=True, actuator="valve", valve_lag=True),
                        inputs="control")
    assert lag.nstates == 26 and lag.ninputs == 5 and lag.state_labels[-1] == "x_v5"
    assert lag.input_labels == [f"x_v{i}" for i in range(1, 6)]
    dist = linear_system(build_plant(active=True), inputs="disturbance")
    assert tuple(dist.input_labels) == DISTURBANCE_NAMES
    with pytest.raises(ValueError, match="passive plant has no control inputs"):
        linear_system(build_plant(active=False), inputs="control")
    with pytest.raises(ValueError, match="unknown input set 'road'"):
        linear_system(build_plant(active=False), inputs="road")


def test_pressure_states_are_in_mpa():
    """Force loop: dp_L/dt = (F_d/(A_p 1e6) - p_L)/tau_F - beta p_L at rest."""
    sys = linear_system(build_plant(active=True), inputs="control")
    h = P.hydraulics
    A, B = np.asarray(sys.A), np.asarray(sys.B)
    assert A[16, 16] == pytest.approx(-(1 / h.tau_F + h.beta), rel=1e-12)
    assert B[16, 0] == pytest.approx(1 / (h.A_p * h.tau_F * 1e6), rel=1e-12)
    # output F_h1 = A_p P_L1 [N] from the MPa state
    C = np.asarray(sys.C)
    assert C[sys.output_labels.index("F_h1"), 16] == pytest.approx(h.A_p * 1e6, rel=1e-14)


def _bump_difference(sim, sys, amplitude):
    """(nonlinear - linear) / amplitude of z_c and pitch on a one-sided bump."""
    t = time_grid(4.0, 1e-3)
    road = bump_road(t, amplitude=amplitude, length=2.0, speed=10.0, side="left")
    res = sim.run(road)
    w = np.column_stack([road.height, road.rate, np.zeros((t.size, 2))])
    # the simulator holds road and rate over each step: ZOH discretisation is exact for that
    lin = control.forced_response(control.c2d(sys, 1e-3, "zoh"), t, w.T, return_states=True)
    idx = [sys.state_labels.index(n) for n in ("z_c", "pitch")]
    x_lin = lin.states[idx].T
    return (res.states[:, idx] - x_lin) / amplitude, x_lin / amplitude


def test_linear_and_nonlinear_agree_at_small_amplitude(passive_sys, passive_sim):
    """A 1 mm bump under the left wheels (heave, pitch and roll all move).

    The difference is the damper's ``zeta c v |v|`` term, so relative to the
    response it is proportional to the amplitude: measured 7.5e-4 (z_c) and
    1.3e-3 (pitch) at 1 mm, half that at 0.5 mm. Extrapolated to zero
    amplitude (``2 e(A/2) - e(A)``) what remains is the RK4 error against the
    exact ZOH discretisation, measured 1.2e-7 and 2.7e-7 of the peak (the
    2.6e-7 of docs/model.md). Asserted: 3e-3 at 1 mm, the halving within 10 %,
    and 1e-5 for the remainder.
    """
    sim = passive_sim
    e1, x1 = _bump_difference(sim, passive_sys, 1e-3)
    e2, _ = _bump_difference(sim, passive_sys, 5e-4)
    peak = np.max(np.abs(x1), axis=0)
    rel1 = np.max(np.abs(e1), axis=0) / peak
    rel2 = np.max(np.abs(e2), axis=0) / peak
    assert np.all(peak > 0) and np.all(rel1 < 3e-3), rel1
    np.testing.assert_allclose(rel1 / rel2, 2.0, rtol=0.1)
    assert np.all(np.max(np.abs(2 * e2 - e1), axis=0) / peak < 1e-5)


# --------------------------------------------------------------------------- modes
def _mode(rows, name):
    return [r for r in rows if r["dominant"] == name]


def test_passive_modal_table(passive_modes):
    """Body modes 1-1.5 Hz, seat 5.3 Hz, wheel hop 11-11.5 Hz (measured values).

    Measured: heave 0.984 Hz (zeta 0.18), pitch 1.282 (0.33), roll 1.472
    (0.32), seat 5.303 (0.09), front wheels 11.04 (0.24), rear 11.45-11.54
    (0.32). The ranges fail for a wrong arm, mass or a missing tyre/spring:
    e.g. dropping the seat from the body would move heave to 1.14 Hz.
    """
    rows = passive_modes
    assert len(rows) == 8 and all(r["oscillatory"] for r in rows)
    expect = {"z_c": (0.95, 1.02), "pitch": (1.25, 1.32), "roll": (1.44, 1.50),
              "z_us5": (5.2, 5.4), "z_us1": (10.9, 11.2), "z_us2": (10.9, 11.2),
              "z_us3": (11.3, 11.7), "z_us4": (11.3, 11.7)}
    for name, (lo, hi) in expect.items():
        (row,) = _mode(rows, name)
        assert lo < row["frequency_hz"] < hi, (name, row)
        assert row["share"] > 0.45
        assert 0.05 < row["damping"] < 0.4
        re_, im = row["eigenvalue"]
        assert row["frequency_hz"] == pytest.approx(np.hypot(re_, im) / (2 * np.pi))
        assert row["time_constant_s"] == pytest.approx(-1 / re_)
    assert [r["frequency_hz"] for r in rows] == sorted(r["frequency_hz"] for r in rows)


def test_participation_equals_kinetic_energy_share_when_undamped(passive_plant):
    """Notes of modal_table: without damping, share = M_jj phi_j^2 / phi^T M phi."""
    p = P.with_overrides({**{f"c_s{i}": 0.0 for i in range(1, 6)},
                          **{f"c_t{i}": 0.0 for i in range(1, 5)}})
    sys = linear_system(passive_plant, p)
    rows = modal_table(sys)
    M, _, K = _hand_derived_passive(p)
    w2, phi = np.linalg.eig(np.linalg.solve(M, K))
    for row in rows:
        j = int(np.argmin(np.abs(np.sqrt(w2) - 2 * np.pi * row["frequency_hz"])))
        energy = np.diag(M) * phi[:, j] ** 2
        energy /= energy.sum()
        k = int(np.argmax(energy))
        assert POSITION_NAMES[k] == row["dominant"]
        assert row["share"] == pytest.approx(energy[k], rel=1e-6)
        assert row["damping"] == pytest.approx(0.0, abs=1e-9)


def test_active_modal_table_real_modes_and_force_loop():
    rows = modal_table(linear_system(build_plant(active=True)))
    assert len(rows) == 15
    loop = [r for r in rows if r["dominant"].startswith("p_L")]
    assert len(loop) == 5
    for r in loop:
        assert not r["oscillatory"]
        assert r["time_constant_s"] == pytest.approx(1 / (1 / P.hydraulics.tau_F + 1), rel=1e-6)
        assert r["damping"] == 1.0


def test_modal_table_of_a_matrix_and_errors():
    A = np.array([[0.0, 1.0], [-4.0 * np.pi**2, -0.8 * np.pi]])  # 1 Hz, zeta 0.2
    (row,) = modal_table(A, ["q", "dq"])
    assert row["frequency_hz"] == pytest.approx(1.0) and row["damping"] == pytest.approx(0.2)
    assert row["dominant"] == "q" and row["share"] == pytest.approx(1.0)
    real = modal_table(np.diag([-2.0, -5.0]))
    assert [r["time_constant_s"] for r in real] == pytest.approx([0.5, 0.2])
    assert real[0]["dominant"] == "x[0]"
    with pytest.raises(ValueError, match="square"):
        modal_table(np.ones((2, 3)))
    with pytest.raises(ValueError, match="3 state names for 2 states"):
        modal_table(A, ["a", "b", "c"])
    assert "z_c" in L.format_modal_table(modal_table(linear_system(build_plant(False))))


# --------------------------------------------------------------------------- operating point
def test_operating_point_forms(passive_plant):
    op = operating_point(passive_plant, {"z_c": 0.01, "droll": 0.1})
    assert op.x[0] == 0.01 and op.x[passive_plant.state_index("droll")] == 0.1
    op = operating_point(passive_plant, {"x": [0.0] * 16, "d": {"T_x": 100.0}})
    assert op.d[8] == 100.0 and op.u.shape == (0,)
    act = build_plant(active=True)
    op = operating_point(act, {"u": [10.0, 0, 0, 0, 0]})
    assert op.u[0] == 10.0 and op.x.shape == (21,)


@pytest.mark.parametrize("spec,message", [
    ({"x": [0.0] * 15}, "state x must have 16 entries"),
    ({"z_q": 1.0}, "unknown state name 'z_q'; valid: z_c"),
    ({"x": {"pitch": float("nan")}}, "state x pitch must be finite"),
    ({"z_c": "high"}, "state z_c must be a real number"),
    ({"x": [0.0] * 16, "z_c": 1.0}, "not both"),
    ({"d": [0.0] * 3}, "disturbance d must have 10 entries"),
    ([1, 2], "must be a JSON object"),
])
def test_operating_point_errors(passive_plant, spec, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        operating_point(passive_plant, spec)


def test_nonlinear_operating_point_changes_the_model(tmp_path):
    """Away from rest the cubic spring stiffens: k (1 + 3 zeta x^2)."""
    plant = build_plant(active=False)
    path = tmp_path / "at.json"
    # corner 1 extended by 5 cm (at 10 cm it would sit on its rebound stop, docs/model.md)
    path.write_text(json.dumps({"z_us1": -0.05}))
    op = load_operating_point(path, plant)
    A0 = np.asarray(linear_system(plant).A)
    A1 = np.asarray(linear_system(plant, x=op.x).A)
    k = P.vehicle.k_s[0]
    dk = (A1 - A0)[11, 3] * P.vehicle.M_us[0]
    assert dk == pytest.approx(-3 * 0.1 * k * 0.05**2, rel=1e-9)


# --------------------------------------------------------------------------- files
def test_mat_file_for_matlab(tmp_path, passive_sys):
    path = write_linear_system(passive_sys, tmp_path / "lin.mat", metadata={"plant": "passive"})
    m = loadmat(path)
    for k in "ABCD":
        assert m[k].dtype == np.float64
        np.testing.assert_array_equal(m[k], np.asarray(getattr(passive_sys, k)))
    assert m["StateName"].shape == (16, 1) and m["StateName"].dtype == object
    assert [c.item() for c in m["StateName"].ravel()] == list(passive_sys.state_labels)
    assert [c.item() for c in m["InputName"].ravel()] == list(passive_sys.input_labels)
    assert [c.item() for c in m["OutputName"].ravel()] == list(passive_sys.output_labels)
    assert json.loads(str(m["metadata"][0]))["plant"] == "passive"


@pytest.mark.parametrize("fmt", ["npz", "json", "mat"])
def test_file_round_trip(tmp_path, fmt):
    sys = linear_system(build_plant(active=True))
    back = read_linear_system(write_linear_system(sys, tmp_path / f"lin.{fmt}"))
    for k in "ABCD":
        np.testing.assert_array_equal(np.asarray(getattr(back, k)), np.asarray(getattr(sys, k)))
    assert back.state_labels == sys.state_labels
    assert back.input_labels == sys.input_labels
    assert back.output_labels == sys.output_labels
    assert back.name == sys.name


def test_file_errors(tmp_path, passive_sys):
    with pytest.raises(ValueError, match="unknown format 'csv'"):
        write_linear_system(passive_sys, tmp_path / "lin.csv")
    with pytest.raises(ValueError, match="does not exist"):
        read_linear_system(tmp_path / "none.npz")


# --------------------------------------------------------------------------- command line
def test_cli_writes_files_and_prints_modes(tmp_path, capsys):
    out = tmp_path / "lin"
    assert main(["--plant", "passive", "--format", "mat", "--out", str(out)]) == 0
    m = loadmat(out / "linear_model.mat")
    assert m["A"].shape == (16, 16) and m["B"].shape == (16, 10)
    text = capsys.readouterr().out
    assert "16 states, 10 inputs" in text and "z_us5" in text and "dominant" in text
    at = tmp_path / "at.json"
    at.write_text(json.dumps({"x": {"p_L1": 1.0}, "u": [100, 0, 0, 0, 0]}))
    assert main(["--plant", "active", "--valve-lag", "--at", str(at), "--format", "json",
                 "--set", "mu=50", "--overwrite", "--out", str(out)]) == 0
    data = json.loads((out / "linear_model.json").read_text())
    assert len(data["state_names"]) == 26 and data["input_names"][0] == "F_d1"
    assert data["metadata"]["operating_point"]["x"][16] == 1.0
    assert data["metadata"]["parameters"]["mu"] == 50.0
    assert main(["--plant", "active", "--actuator", "valve", "--inputs", "control",
                 "--format", "npz", "--overwrite", "--out", str(out)]) == 0
    assert read_linear_system(out / "linear_model.npz").input_labels[0] == "x_v1"


@pytest.mark.parametrize("content,message", [
    ('{"x": [0, 0]}', "state x must have 16 entries"),
    ('{"wheel": 0.1}', "unknown state name 'wheel'"),
    ('{"z_c": NaN}', "state z_c must be finite"),
    ("not json", "is not JSON"),
    (None, "does not exist"),
])
def test_cli_bad_operating_point(tmp_path, capsys, content, message):
    at = tmp_path / "at.json"
    if content is not None:
        at.write_text(content)
    code = run_main(main, ["--at", str(at), "--out", str(tmp_path / "never")])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1
    assert not (tmp_path / "never").exists()


def test_cli_errors_are_one_line(tmp_path, capsys):
    def run(*args):
        return run_in_process(main, [*args, "--out", str(tmp_path / "x")], capsys)
    res = run("--format", "xls")
    assert res.returncode == 2 and "invalid choice: 'xls'" in res.stderr
    res = run("--set", "M_s=-3")
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert "sprung mass M_s must be positive, got -3.0 kg" in res.stderr


@pytest.mark.slow
def test_python_m_analysis_linearize_refuses_a_bad_option(tmp_path):
    """Smoke test of the entry point."""
    res = subprocess.run([sys.executable, "-m", "analysis.linearize", "--set", "M_s=-3",
                          "--out", str(tmp_path / "x")], capture_output=True, text=True,
                         timeout=120, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert "sprung mass M_s must be positive, got -3.0 kg" in res.stderr


# --------------------------------------------------------------------------- docstrings
def _documented(doc):
    section = re.search(r"Parameters\n\s*-+\n(.*?)(\n\s*\n\s*[A-Z][a-z]+\n\s*-+\n|\Z)", doc, re.S)
    names = set()
    for line in (section.group(1).splitlines() if section else []):
        m = re.match(r"^\s{0,8}\**([A-Za-z_][\w, ]*?)\s*:", line)
        if m:
            names.update(n.strip() for n in m.group(1).split(","))
    return names


@pytest.mark.parametrize("module", [
    "analysis.linearize", "analysis.linear.point", "analysis.linear.system",
    "analysis.linear.modes", "analysis.linear.files", "model.controllers.lqr",
    "model.evaluation.cases", "analysis.compare", "analysis.comparison.budget",
    "analysis.comparison.seeds", "analysis.comparison.lineup", "analysis.comparison.spread",
    "analysis.comparison.run", "analysis.comparison.tables", "analysis.comparison.figures",
    "analysis.comparison.pages", "analysis.comparison.files", "analysis.report",
    "analysis.reporting.texts", "analysis.reporting.collect", "analysis.reporting.build",
    "model.evaluation.metrics", "model.evaluation.comfort", "analysis.contenders"])
def test_public_functions_document_their_parameters(module):
    mod = importlib.import_module(module)
    for name in mod.__all__:
        obj = getattr(mod, name)
        if inspect.isfunction(obj) and obj.__module__ == module:
            doc = inspect.getdoc(obj) or ""
            assert "Returns" in doc, f"{module}.{name} has no Returns section"
            missing = set(inspect.signature(obj).parameters) - _documented(doc)
            assert not missing, f"{module}.{name}: undocumented {sorted(missing)}"


# ---------------------------------------------------------------- faults of the command line

@pytest.fixture
def no_work(monkeypatch):
    """Fail the test if anything is linearised."""
    def refuse(*args, **kwargs):
        raise AssertionError("work was done before the input was checked")
    monkeypatch.setattr(L, "export_linear_system", refuse)


@pytest.mark.parametrize("at, text", [
    ("{folder}", "operating-point file {folder} is a folder"),
    ("/dev/zero", "operating-point file /dev/zero is not a regular file"),
    ("{bad}", "operating-point file {bad} is not JSON"),
    ("{latin}", "operating-point file {latin} is not UTF-8 text"),
    ("{deep}", "operating-point file {deep} is nested 100000 levels deep"),
    ("", "--at must not be empty"),
])
def test_linearize_bad_operating_point_file_names_it(at, text, tmp_path, capsys, no_work):
    files = {"folder": tmp_path / "d", "bad": tmp_path / "bad.json",
             "latin": tmp_path / "latin.json", "deep": tmp_path / "deep.json"}
    files["folder"].mkdir()
    files["bad"].write_text('{"x": [1, 2')
    files["latin"].write_bytes(b'{"z_c": "\xe9"}')
    files["deep"].write_text("[" * 100_000 + "]" * 100_000)
    assert run_main(main, ["--at", at.format(**files), "--out", str(tmp_path / "o")]) == 2
    assert text.format(**files) in one_error_line(capsys)


def test_linearize_a_non_finite_model_is_one_line(tmp_path, capsys):
    at = tmp_path / "far.json"
    at.write_text(json.dumps({"z_c": 1e300}))
    assert run_main(main, ["--at", str(at), "--out", str(tmp_path / "o")]) == 2
    assert "the linearised model is not finite at this operating point" in one_error_line(capsys)


def test_linearize_writes_a_result_set(tmp_path):
    out = tmp_path / "out"
    assert main(["--format", "json", "--out", str(out)]) == 0
    doc = verify_file_set(out, L.MANIFEST)
    assert list(doc["files"]) == ["linear_model.json"]
    sys_ = L.read_linear_system(out / "linear_model.json")
    assert sys_.nstates == 16


def test_linearize_in_another_format_replaces_the_earlier_model_file(tmp_path):
    assert main(["--format", "npz", "--out", str(tmp_path)]) == 0
    with pytest.raises(ValueError, match="holds a result of other settings .* --overwrite"):
        main(["--format", "mat", "--out", str(tmp_path)])
    assert (tmp_path / "linear_model.npz").exists()
    assert main(["--format", "mat", "--overwrite", "--out", str(tmp_path)]) == 0
    assert not (tmp_path / "linear_model.npz").exists()
    assert list(verify_file_set(tmp_path, L.MANIFEST)["files"]) == ["linear_model.mat"]
