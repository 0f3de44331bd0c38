"""Relief-valve integration study behind the default integrator (docs/model.md, relief).

The relief valve adds the eigenvalue ``-sigma dQ_r/dP_L`` (``-sigma K_r`` on its
linear branch) to each pressure equation: ``sigma K_r h`` = 14.4 at 1 ms for
the catalogue-class gain ``K_r`` = 3.2e-10 m^3/(s Pa), beyond the 2.785 that
classical RK4 keeps stable. This script measures the candidate ways of
integrating it, side by side, on the run of docs/model.md that opens the
reliefs (Fig. 13b: 0.1 Hz square road, 10 cm, 20 s, from each contender's
rest state), for the main job's tuned ABCF (``tests/tuning/data``) and the
LQR contender at equal authority (:mod:`analysis.contenders`):

``rk4``
    classical RK4 (today's integrator) at the gain of the candidates;
``rk4-small-gain``
    classical RK4 with the former numerical-limit gain 2.2e-11;
``exp-rk4``
    the model's step (:func:`model.integrator.rk4_step`): RK4 whose pressure
    stage rates are multiplied by ``phi_1(h lambda) = (e^z - 1)/z`` at the
    stage, ``lambda = -sigma dQ_r/dP_L`` (each stage takes the increment of
    the exact flow of its linearised stiff part; exactly RK4 where the relief
    is closed);
``be-rk4``
    the same with ``1/(1 - h lambda)`` (the increment of a backward Euler step);
``cn-rk4``
    the same with ``1/(1 - h lambda/2)`` (the increment of a Crank-Nicolson step);
``substep-m``
    each stage's pressure rate from ``m`` explicit Euler sub-steps of the
    pressure equations over ``h`` with the motion frozen at the stage;
``clamp``
    RK4 without relief flow, then ``|P_L|`` projected onto the cracking
    pressure after each step (an ideal relief: the flow is the multiplier);
``rk4/n``
    classical RK4 at ``h/n`` (the brute-force reference of cost ``n``).

Each scheme also runs the test run of docs/model.md that hits every limit
(10 cm, 1 Hz square road, zero force commands, 1.2 s) against CVODES, and the
energy test (a locked valve from a state in the stops, in the air and above
the relief's cracking pressure, no road: the largest rise of the energy in
one step over the initial energy).

For each: peak ``|P_L|/P_s``, ``J`` (sum of the ISE of the five controlled
points, the paper's eq. 20) at ``h`` = 1 ms and at ``h/2``, the error of the
state against CVODES (rtol 1e-10) over the first 6 s (both road jumps,
+A at 0 s and -2A at 5 s), and the wall time per step, all schemes timed in
the same run, interleaved, medians of repeats; then (block ``timing``) the
model's step against today's classical RK4 with the former gain, for the
compiled simulator and the batched lane kernel, 15 interleaved repeats.
Prints each row as it is measured; ``--json FILE`` writes the record of
:mod:`bench._timing`: peaks, J and the agreements in ``results``, every wall time
and cost ratio with the machine in ``machine``. ``--quick`` runs the model's step,
classical RK4 at both gains and the LQR alone on a 2 s road (a check of the
script, not the study).

Run: python -m bench.relief_study [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Callable, Iterator

import casadi as ca
import numpy as np

import model.integrator as integrator
from analysis.contenders import abcf, lqr, rest_state
from bench._timing import Record
from model.controllers.abcf import ClosedLoopSettings
from model.controllers.lqr import DEFAULT_FORCE_BOUND
from model.dynamics import PRESSURE_SCALE, Plant
from model.feedback import CONTROLLED_POINTS
from model.integrator import plant_parameter_index
from model.parameters import Parameters
from model.reference import reference_states
from model.roads.profile import RoadProfile, time_grid
from model.roads.profiles import square_road

MAIN_JOB = Path(__file__).resolve().parent.parent / "tests" / "tuning" / "data" / "main_job_seed0_centres.json"
REALISTIC_GAIN = Parameters().limits.relief_gain
"""m^3/(s Pa): the model's default, 20 L/min through the relief at a 10 % pressure rise of
P_s (docs/model.md, limits)."""
SMALL_GAIN = 2.2e-11
"""m^3/(s Pa): the largest gain classical RK4 keeps stable at 1 ms."""
RK4_LIMIT = 2.785

Step = Callable[[Plant, ca.SX, ca.SX, ca.SX, ca.SX, ca.SX], ca.SX]


def _pressure_slice(plant: Plant) -> slice:
    idx = [i for i, n in enumerate(plant.state_names) if n.startswith("p_L")]
    return slice(idx[0], idx[-1] + 1)


def _relief_rate(plant: Plant, x: ca.SX, p: ca.SX) -> ca.SX:
    """``lambda = -sigma dQ_r/dP_L`` of each pressure [1/s] (<= 0)."""
    g = {n: p[plant_parameter_index(n)] for n in
         ("sigma", "P_s", "relief_crack", "relief_band", "relief_gain", "relief_on")}
    P_L = PRESSURE_SCALE * x[_pressure_slice(plant)]
    w = g["relief_band"] * g["P_s"]
    e = ca.fmax(ca.fabs(P_L) - g["relief_crack"] * g["P_s"], 0)
    return -g["sigma"] * g["relief_on"] * g["relief_gain"] * ca.fmin(e, w) / w


def _rk4_with(stage_rate: Callable[[ca.SX], ca.SX]) -> Callable[..., ca.SX]:
    """Classical RK4 whose stage rates go through ``stage_rate(plant, x, rate, h)``."""
    def step(plant, x, u, d, p, h):
        def k(s):
            return stage_rate(plant, s, plant.ode(s, u, d, p), u, d, p, h)
        k1 = k(x)
        k2 = k(x + h / 2 * k1)
        k3 = k(x + h / 2 * k2)
        k4 = k(x + h * k3)
        return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return step


def _replace_pressures(plant: Plant, rate: ca.SX, new: ca.SX) -> ca.SX:
    s = _pressure_slice(plant)
    return ca.vertcat(rate[:s.start], new, rate[s.stop:])


def _w_rate(plant, x, rate, u, d, p, h):
    lam = _relief_rate(plant, x, p)
    return _replace_pressures(plant, rate, rate[_pressure_slice(plant)] / (1 - h * lam))


def _cn_rate(plant, x, rate, u, d, p, h):
    lam = _relief_rate(plant, x, p)
    return _replace_pressures(plant, rate, rate[_pressure_slice(plant)] / (1 - h / 2 * lam))


def _substep_rate(m: int):
    def rate_fn(plant, x, rate, u, d, p, h):
        s = _pressure_slice(plant)
        y = x
        r = rate
        for j in range(m):
            if j:
                r = plant.ode(y, u, d, p)
            y = _replace_pressures(plant, y, y[s] + h / m * r[s])
        return _replace_pressures(plant, rate, (y[s] - x[s]) / h)
    return rate_fn


def _plain(step: Step) -> Step:
    return step


def _rk4_substeps(n: int) -> Step:
    def step(plant, x, u, d, p, h):
        for _ in range(n):
            x = _ORIGINAL_STEP(plant, x, u, d, p, h / n)
        return x
    return step


def _clamp_step(plant, x, u, d, p, h):
    x1 = _ORIGINAL_STEP(plant, x, u, d, p, h)
    s = _pressure_slice(plant)
    cap = p[plant_parameter_index("relief_crack")] * p[plant_parameter_index("P_s")]
    cap = cap / PRESSURE_SCALE
    return _replace_pressures(plant, x1, ca.fmin(ca.fmax(x1[s], -cap), cap))


def _classical_rk4(plant, x, u, d, p, h):
    k1 = plant.ode(x, u, d, p)
    k2 = plant.ode(x + h / 2 * k1, u, d, p)
    k3 = plant.ode(x + h / 2 * k2, u, d, p)
    k4 = plant.ode(x + h * k3, u, d, p)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


_ORIGINAL_STEP = _classical_rk4


QUICK_SCHEMES = ("rk4-small-gain", "rk4", "exp-rk4")
"""The schemes of ``--quick``."""


def schemes(quick: bool) -> dict[str, tuple[Step, dict]]:
    """Name -> (step, parameter overrides); with ``quick`` only :data:`QUICK_SCHEMES`."""
    real = {"relief_gain": REALISTIC_GAIN}
    out = {
        "rk4-small-gain": (_classical_rk4, {"relief_gain": SMALL_GAIN}),
        "rk4": (_classical_rk4, real),
        "exp-rk4": (integrator.rk4_step, real),
        "be-rk4": (_rk4_with(_w_rate), real),
        "cn-rk4": (_rk4_with(_cn_rate), real),
        "substep-8": (_rk4_with(_substep_rate(8)), real),
        "clamp": (_clamp_step, {"relief_on": 0.0}),
        "rk4/14": (_rk4_substeps(14), real),
    }
    return {k: v for k, v in out.items() if k in QUICK_SCHEMES} if quick else out


@contextlib.contextmanager
def integrated_by(step: Step) -> Iterator[None]:
    """Build steppers with ``step`` instead of the model's own RK4 step."""
    saved = integrator.rk4_step
    integrator.rk4_step = step
    try:
        yield
    finally:
        integrator.rk4_step = saved


def contenders(quick: bool = False):
    """The main job's ABCF and the LQR at equal authority (the LQR alone with ``quick``)."""
    data = json.loads(MAIN_JOB.read_text())
    centres = np.array(data["centres_table3_layout"]).T
    cl = data["settings"]["closed_loop"]
    settings = ClosedLoopSettings()
    for key in ("gain_e", "gain_de", "actuator", "compensation", "valve_lag"):
        assert getattr(settings, key) == cl[key], key
    both = [abcf(centres, settings, source="main job seed 0", force_bound=DEFAULT_FORCE_BOUND),
            lqr(force_bound=DEFAULT_FORCE_BOUND)]
    return both[1:] if quick else both


def fig13b_road(duration: float, dt: float, amplitude: float = 0.1) -> RoadProfile:
    return square_road(time_grid(duration, dt), amplitude=amplitude, frequency=0.1)


def cost_J(res) -> float:
    return float(sum(np.sum(res.output(n) ** 2) * res.dt for n in CONTROLLED_POINTS))


def peak_ratio(res, P_s: float) -> float:
    P = np.column_stack([res.output(f"P_L{i}") for i in range(1, 6)])
    return float(np.abs(P).max() / P_s)


def run_study(quick: bool) -> tuple[dict, dict]:
    """Each scheme on the Fig. 13b point, at h and h/2, against CVODES, and its cost.

    Returns the results and the wall times (``us_per_step``, ``cost_ratio`` against
    classical RK4 at the small gain, CVODES's ``wall_s``) of each contender and scheme."""
    duration = 2.0 if quick else 20.0
    ref_window = 0.5 if quick else 6.0
    repeats = 2 if quick else 7
    base = Parameters()
    P_s = base.hydraulics.P_s
    walls: dict = {}
    out: dict = {"road": {"kind": "square", "frequency_Hz": 0.1, "amplitude_m": 0.1,
                          "duration_s": duration, "h_s": 1e-3},
                 "realistic_gain": REALISTIC_GAIN, "small_gain": SMALL_GAIN,
                 "sigma_K_h": base.hydraulics.sigma * REALISTIC_GAIN * 1e-3,
                 "reference": {"kind": "cvodes", "rtol": 1e-10, "atol": 1e-12,
                               "window_s": ref_window},
                 "repeats": repeats, "contenders": {}}
    for c in contenders(quick):
        x0 = rest_state(c)
        entry: dict = {}
        sims = {}
        for name, (step, over) in schemes(quick).items():
            par = base.with_overrides(over)
            with integrated_by(step):
                sims[name] = (c.simulator(), c.simulator(outputs=False), par)
            row = {}
            for dt in (1e-3, 5e-4):
                try:
                    r = sims[name][0].run(fig13b_road(duration, dt), par, x0=x0)
                    row[f"J_h{dt * 1e3:g}ms"] = cost_J(r)
                    row[f"peak_h{dt * 1e3:g}ms"] = peak_ratio(r, P_s)
                    row[f"relief_fraction_h{dt * 1e3:g}ms"] = r.flags()["relief_active"]
                except Exception as err:  # diverged: recorded, not raised
                    row[f"J_h{dt * 1e3:g}ms"] = None
                    row[f"peak_h{dt * 1e3:g}ms"] = None
                    row.setdefault("error", f"h = {dt:g}: {type(err).__name__}: {err}"[:200])
            if row["J_h1ms"] is not None and row["J_h0.5ms"] is not None:
                row["J_h_vs_h2_percent"] = 100 * (row["J_h1ms"] / row["J_h0.5ms"] - 1)
            entry[name] = row
            print(c.name, name, {k: v for k, v in row.items() if k != "error"},
                  row.get("error", ""), flush=True)
        # CVODES reference on the window, realistic gain (and ideal clamp has no reference)
        road = fig13b_road(ref_window, 1e-3)
        par = base.with_overrides({"relief_gain": REALISTIC_GAIN})
        t0 = time.perf_counter()
        X = reference_states(sims["exp-rk4"][0].plant, road, par, controller=c.controller,
                             x0=x0)
        ref_wall = time.perf_counter() - t0
        s = slice(16, 21)
        Pref = np.abs(X[:, s]).max() * PRESSURE_SCALE / P_s
        zs = _controlled(sims["exp-rk4"][0].plant, X, road, par)
        J_ref = float(np.sum(zs ** 2) * 1e-3)
        entry["cvodes"] = {"J_window": J_ref, "peak_window": float(Pref)}
        wall: dict = {"cvodes_wall_s": ref_wall}
        for name, (sim, _, p_s) in sims.items():
            if name == "rk4-small-gain":
                continue
            try:
                r = sim.run(road, p_s, x0=x0)
            except Exception as err:
                entry[name]["vs_cvodes"] = f"{type(err).__name__}"
                continue
            err_q = np.abs(r.states[:, :8] - X[:, :8]).max() / np.abs(X[:, :8]).max()
            err_p = np.abs(r.states[:, s] - X[:, s]).max() / np.abs(X[:, s]).max()
            entry[name]["vs_cvodes"] = {
                "position_error_over_peak": float(err_q),
                "pressure_error_over_peak": float(err_p),
                "J_window_error_percent": 100 * (cost_J(r) / J_ref - 1),
                "peak_window": peak_ratio(r, P_s)}
        # cost per step: all schemes interleaved, medians of repeats
        road = fig13b_road(duration, 1e-3)
        times: dict[str, list[float]] = {n: [] for n in sims}
        for _ in range(repeats):
            for name, (_, fast, p_s) in sims.items():
                t0 = time.perf_counter()
                try:
                    fast.run(road, p_s, x0=x0)
                except Exception:
                    pass
                times[name].append((time.perf_counter() - t0) / road.t.size)
        base_t = statistics.median(times["rk4-small-gain"])
        for name, ts in times.items():
            wall[name] = {"us_per_step": 1e6 * statistics.median(ts),
                          "cost_ratio": statistics.median(ts) / base_t}
        out["contenders"][c.name] = entry
        walls[c.name] = wall
    return out, walls


def every_limit_run(quick: bool) -> tuple[dict, dict]:
    """Each scheme on the run hitting every limit, against CVODES; and the energy test.

    Returns the results and CVODES's wall times; with ``quick`` the run lasts 0.6 s at
    h alone and the energy test 0.5 s."""
    from model.simulation import Simulator
    par = Parameters().with_overrides({"relief_gain": REALISTIC_GAIN})
    duration = 0.6 if quick else 1.2
    out: dict = {"duration_s": duration}
    refs = {}
    for dt in ((1e-3,) if quick else (1e-3, 5e-4)):
        road = square_road(time_grid(duration, dt), amplitude=0.1, frequency=1.0)
        t0 = time.perf_counter()
        refs[dt] = (road, reference_states(Simulator(active=True).plant, road, par),
                    time.perf_counter() - t0)
    walls = {f"cvodes_h{dt * 1e3:g}ms_s": refs[dt][2] for dt in refs}
    for name, (step, over) in schemes(quick).items():
        p_s = Parameters().with_overrides(over)
        with integrated_by(step):
            sim = Simulator(active=True)
            valve = Simulator(active=True, actuator="valve")
        row: dict = {}
        for dt, (road, X, _) in refs.items():
            key = f"h{dt * 1e3:g}ms"
            try:
                r = sim.run(road, p_s)
            except Exception as err:
                row[key] = f"{type(err).__name__}"
                continue
            e = np.abs(r.states - X)
            s_p = slice(16, 21)
            row[key] = {"position_error_m": float(e[:, :8].max()),
                        "rate_error_m_s": float(e[:, 8:16].max()),
                        "pressure_error_over_peak": float(
                            e[:, s_p].max() / np.abs(X[:, s_p]).max()),
                        "pressure_rms_error_over_peak": float(
                            np.sqrt(np.mean(e[:, s_p] ** 2)) / np.abs(X[:, s_p]).max()),
                        "relief_fraction": r.flags()["relief_active"]}
        row["energy_max_rise_over_E0"] = _energy_rise(valve, p_s, 0.5 if quick else 3.0)
        out[name] = row
        print("every limit", name, row, flush=True)
    return out, walls


def _energy_rise(sim, par: Parameters, duration: float) -> float | str:
    plant = sim.plant
    x0 = np.zeros(plant.nx)
    x0[0], x0[3:7], x0[7], x0[8] = 0.05, [0.09, -0.05, 0.06, -0.13], -0.02, -0.5
    P_s = par.hydraulics.P_s
    x0[16:21] = np.array([1.3, -1.2, 0.5, 1.1, -1.4]) * P_s / PRESSURE_SCALE
    t = time_grid(duration, 1e-3)
    road = RoadProfile(t, np.zeros((t.size, 4)), np.zeros((t.size, 4)), "flat")
    try:
        r = sim.run(road, par, x0=x0)
    except Exception as err:
        return f"{type(err).__name__}"
    E = np.array(plant.energy.map(t.size)(r.states.T, np.zeros((10, t.size)),
                                          par.to_vector())).ravel()
    E = E + np.sum((r.states[:, 16:21] * PRESSURE_SCALE) ** 2, axis=1) / (
        2 * par.hydraulics.sigma)
    return float(np.diff(E).max() / E[0])


def timing(repeats: int, quick: bool = False) -> dict:
    """Wall time per step of the model's step against classical RK4 ("today's"), side by
    side in one run, interleaved, medians: the compiled simulator (states only) on one run
    and the batched cost runner of tuning and the sweeps (lane kernel) on 8 runs, for the
    ABCF and the LQR on the Fig. 13b road, with the relief at the catalogue gain (model)
    and at the former numerical limit (classical RK4)."""
    par_new = Parameters()
    par_old = Parameters().with_overrides({"relief_gain": SMALL_GAIN})
    out: dict = {"repeats": repeats}
    road = fig13b_road(2.0 if quick else 20.0, 1e-3)
    for c in contenders(quick):
        x0 = rest_state(c)
        runs = {}
        for name, step, par in (("classical rk4, K_r = 2.2e-11", _classical_rk4, par_old),
                                ("model (exp-rk4), K_r = 3.2e-10", integrator.rk4_step,
                                 par_new)):
            with integrated_by(step):
                runs[name] = (c.simulator(outputs=False), c.cost_runner(), par)
        t_sim: dict[str, list[float]] = {n: [] for n in runs}
        t_batch: dict[str, list[float]] = {n: [] for n in runs}
        for name, (sim, runner, par) in runs.items():  # warm up (compile, load)
            sim.run(road, par, x0=x0)
            runner.run([road] * 8, par, None, 0.0, 0.0, x0=x0)
        for _ in range(repeats):
            for name, (sim, runner, par) in runs.items():
                t0 = time.perf_counter()
                sim.run(road, par, x0=x0)
                t_sim[name].append((time.perf_counter() - t0) / road.t.size)
                t0 = time.perf_counter()
                runner.run([road] * 8, par, None, 0.0, 0.0, x0=x0)
                t_batch[name].append((time.perf_counter() - t0) / (8 * road.t.size))
        names = list(runs)
        entry = {"kernel": runs[names[0]][1].kernel}
        for label, t in (("simulator", t_sim), ("cost_batch", t_batch)):
            med = {n: statistics.median(v) for n, v in t.items()}
            entry[label] = {"us_per_step": {n: 1e6 * v for n, v in med.items()},
                            "ratio": med[names[1]] / med[names[0]],
                            "ratio_of_each_repeat": [b / a for a, b in zip(t[names[0]],
                                                                          t[names[1]])]}
        out[c.name] = entry
        print("timing", c.name, entry, flush=True)
    return out


def _controlled(plant: Plant, X: np.ndarray, road: RoadProfile, par: Parameters) -> np.ndarray:
    from model.simulation import disturbance_matrix
    D = disturbance_matrix(road, 0.0, 0.0)
    meas = plant.measurements.map(X.shape[0])
    M = np.asarray(meas(X.T, D, par.to_vector()))
    rows = [plant.measurement_index(n) for n in CONTROLLED_POINTS]
    return M[rows, :].T


def main(argv: list[str] | None = None) -> int:
    """Run the study, print its rows and, with ``--json``, write its record.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (``sys.argv[1:]`` when omitted).

    Returns
    -------
    int
        Exit status, 0.
    """
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="the model's step and classical RK4, the LQR, a 2 s road")
    ap.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    args = ap.parse_args(argv)
    record = Record("python -m bench.relief_study " + " ".join(sys.argv[1:] if argv is None
                                                              else argv))
    results, walls = run_study(args.quick)
    results["every_limit"], limit_walls = every_limit_run(args.quick)
    repeats = 2 if args.quick else 15
    timed = timing(repeats, args.quick)
    results["timing"] = {"kernel": {n: e["kernel"] for n, e in timed.items() if n != "repeats"}}
    record.write(args.json, results,
                 {"schemes": walls, "every_limit": limit_walls,
                  "model_against_classical": {n: {k: v for k, v in e.items() if k != "kernel"}
                                              for n, e in timed.items() if n != "repeats"}},
                 {"schemes": results["repeats"], "model_against_classical": repeats})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
