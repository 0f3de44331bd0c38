"""Benchmark: one 10 s simulation, compiled CasADi vs CasADi VM vs SciPy solve_ivp.

The SciPy baseline is what a user would write by hand: a NumPy right-hand
side of the same equations (checked here against the CasADi ODE) integrated
by ``solve_ivp`` (RK45, rtol 1e-6, atol 1e-9). Three cases: passive, active
with a zero force command, and active under the five ABCF controllers
(Table 3 centres; compiled: sampled at every step as in the tuning; SciPy:
the same law, vectorised NumPy, evaluated continuously in the RHS). All three run in this one
process, one after the other, and the script prints medians over repeats
and the ratios measured side by side. Compile time is measured cold (empty
cache folder) and warm (library already cached).

Run: python -m bench.bench_model [--repeats 7] [--scipy-repeats 3] [--quick] [--json FILE]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from bench._timing import Record, median_time

from fuzzy.rules import N_SETS
from model.actuator import (FRICTION_SMOOTHING_RATE, FRICTION_SMOOTHING_SPAN, PRESSURE_SCALE,
                            SQRT_FLOOR)
from model.compute.compiled import CompileOptions
from model.dynamics import N_POSITIONS
from model.parameters import Parameters
from model.roads.profiles import square_road, training_step
from model.roads.profile import time_grid
from model.simulation import Simulator

def numpy_fuzzy_forces(centres: np.ndarray, gains: tuple[float, float]):
    """Hand-written NumPy ABCF law (product/product/COG): (z, v) of the 5 points -> F_d [N]."""
    from fuzzy.rules import RULE_TABLE
    C = np.asarray(centres)[:, np.asarray(RULE_TABLE)]  # (5, 7, 7): C[i, a, b] = c_i[T[a, b]]
    half = (N_SETS - 1) / 2
    apex = np.arange(N_SETS) - half

    def memberships(x, g):
        p = half * np.clip(g * x, -1.0, 1.0)
        return np.maximum(0.0, 1.0 - np.abs(p[:, None] - apex[None, :]))

    def law(z, v):
        u = np.einsum("ia,iab,ib->i", memberships(-z, gains[0]), C, memberships(-v, gains[1]))
        u[4] = -u[4]
        return u
    return law


def numpy_rhs(params: Parameters, active: bool, road_fn, force_law=None):
    """A hand-written NumPy right-hand side of the equations of docs/model.md (eqs 1-10).

    ``force_law(z, v) -> F_d`` closes the loop continuously on the five
    controlled points; without it the force command is zero.
    """
    v, hy = params.vehicle, params.hydraulics
    J = np.column_stack([np.ones(5), v.roll_arms, v.pitch_arms])
    k_s, c_s = np.array(v.k_s), np.array(v.c_s)
    k_t, c_t = np.array(v.k_t), np.array(v.c_t)
    M_b = np.array([v.M_s, v.J_x, v.J_y])
    M_us = np.array(v.M_us)

    def rhs(t, x):
        n = N_POSITIONS
        q, dq = x[:n], x[n:2 * n]
        u_r, du_r = road_fn(t)
        xd = J @ q[:3] - q[3:]
        vd = J @ dq[:3] - dq[3:]
        F = k_s * xd * (1 + v.zeta * xd**2) + c_s * vd * (1 + v.zeta * np.abs(vd))
        out = [dq]
        if active:
            P_L = x[2 * n:2 * n + 5] * PRESSURE_SCALE
            F_h = hy.A_p * P_L
            F_d = 0.0
            if force_law is not None:
                z_s, v_s = J @ q[:3], J @ dq[:3]
                F_d = force_law(np.r_[z_s[:4], q[7]], np.r_[v_s[:4], dq[7]])
            qf = (F_d - F_h) / (hy.A_p * hy.tau_F) + hy.sigma * hy.A_p * vd
            root = np.sqrt(np.maximum(hy.P_s - np.sign(qf) * P_L, SQRT_FLOOR))
            x_v = np.clip(qf / (hy.gamma * root), -hy.x_v_max, hy.x_v_max)
            root_v = np.sqrt(np.maximum(hy.P_s - np.sign(x_v) * P_L, SQRT_FLOOR))
            dP = -hy.beta * P_L - hy.sigma * hy.A_p * vd + hy.gamma * x_v * root_v
            v_sat = np.clip(vd, -FRICTION_SMOOTHING_RATE, FRICTION_SMOOTHING_RATE)
            F = F - (F_h - hy.mu * np.sin(np.pi * v_sat / FRICTION_SMOOTHING_SPAN))
        F_tyre = k_t * (q[3:7] - u_r) + c_t * (dq[3:7] - du_r)
        ddq = np.concatenate([J.T @ (-F) / M_b, (F - np.r_[F_tyre, 0.0]) / M_us])
        out.append(ddq)
        if active:
            out.append(dP / PRESSURE_SCALE)
        return np.concatenate(out)
    return rhs


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark, print its table and, with ``--json``, write it.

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
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--scipy-repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="one repeat of everything")
    ap.add_argument("--json", type=Path, help="also write the numbers to this JSON file")
    args = ap.parse_args(argv)
    record = Record("python -m bench.bench_model " + " ".join(sys.argv[1:] if argv is None
                                                             else argv))
    repeats = 1 if args.quick else args.repeats
    scipy_repeats = 1 if args.quick else args.scipy_repeats
    vm_repeats = 1 if args.quick else max(3, repeats // 2)
    h = training_step()
    road = square_road(time_grid(10.0, h))
    params = Parameters()

    def road_fn(t):
        k = min(int(t / h + 1e-9), road.t.size - 1)
        return road.height[k], road.rate[k]

    print(f"one 10 s run, h = {h * 1e3:.4f} ms ({road.t.size} steps), square road; "
          f"medians over {repeats} repeats (SciPy: {scipy_repeats})")
    from analysis.contenders import abcf
    from model.controllers.abcf import TABLE3, ClosedLoopSettings
    cl = ClosedLoopSettings()
    contender = abcf(TABLE3, cl)
    results: dict = {"steps": int(road.t.size), "step_ms": h * 1e3, "cases": {}}
    timings: dict = {}
    cases = [("passive", False, None, None),
             ("active, zero force command", True, None, None),
             ("active + ABCF controllers (Table 3)", True, contender.controller,
              numpy_fuzzy_forces(TABLE3, (cl.gain_e, cl.gain_de)))]
    for (label, active, controller, law), key in zip(cases, ("passive", "active", "closed_loop")):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            compiled = Simulator(active=active, controller=controller,
                                 compile=CompileOptions(cache=Path(tmp)))
            cold = time.perf_counter() - t0
            t0 = time.perf_counter()
            Simulator(active=active, controller=controller, compile=CompileOptions(cache=Path(tmp)))
            warm = time.perf_counter() - t0
        vm = Simulator(active=active, controller=controller, compile=CompileOptions(enabled=False))
        states_only = Simulator(active=active, controller=controller, outputs=False)
        ops = compiled.stepper.step.n_instructions()
        t_c = median_time(lambda: compiled.run(road, params), repeats)
        t_vm = median_time(lambda: vm.run(road, params), vm_repeats)
        t_x = median_time(lambda: states_only.run(road, params), repeats)
        rhs = numpy_rhs(params, active, road_fn, law)
        x0 = np.zeros(compiled.plant.nx)
        # the hand-written RHS must be the same model (and law) as the CasADi one
        xt = np.random.default_rng(0).normal(size=x0.size) * 1e-2
        xt[16:] *= 10
        d0 = np.r_[road.height[0], road.rate[0], 0, 0]
        u0 = np.zeros(compiled.plant.nu)
        if controller is not None:
            m = compiled.plant.measurements(xt, d0, params.to_vector())
            u0 = np.array(controller.law(m, controller.theta)).ravel()
        ref = np.array(compiled.plant.ode(xt, u0, d0, params.to_vector())).ravel()
        assert np.allclose(rhs(0.0, xt), ref, rtol=1e-9, atol=1e-9), "NumPy RHS differs"
        sol = {}

        def run_scipy():
            sol["r"] = solve_ivp(rhs, (0, road.t[-1]), x0, method="RK45", rtol=1e-6,
                                 atol=1e-9, t_eval=road.t)
        t_s = median_time(run_scipy, scipy_repeats)
        res = compiled.run(road, params)
        diff = np.abs(sol["r"].y.T[:, 0] - res.states[:, 0]).max()
        print(f"\n[{label}]  ops per RK4 step: {ops}")
        print(f"  compile cold {cold:6.2f} s   warm (cached) {warm:6.3f} s")
        print(f"  compiled C           {t_c * 1e3:9.1f} ms   (all {len(res.output_names)} outputs "
              f"recorded every step)")
        print(f"  compiled C, states   {t_x * 1e3:9.1f} ms   (outputs=False)")
        print(f"  CasADi VM            {t_vm * 1e3:9.1f} ms   ratio VM/compiled    {t_vm / t_c:8.1f}x")
        print(f"  SciPy RK45 + NumPy   {t_s * 1e3:9.1f} ms   ratio SciPy/compiled {t_s / t_c:8.1f}x"
              f"   ({sol['r'].nfev} RHS calls; max |z_c| difference {diff:.2e} m)")
        print(f"  {'':20s} {'':9s}      ratio SciPy/compiled states-only {t_s / t_x:8.1f}x")
        results["cases"][key] = {"label": label, "operations": int(ops),
                                 "outputs": len(res.output_names),
                                 "scipy_rhs_calls": int(sol["r"].nfev),
                                 "scipy_max_z_c_difference_m": float(diff)}
        timings[key] = {"compile_cold_s": cold, "compile_warm_s": warm, "compiled_s": t_c,
                        "states_only_s": t_x, "vm_s": t_vm, "scipy_s": t_s}
    record.write(args.json, results, timings,
                 {"compiled": repeats, "states_only": repeats, "vm": vm_repeats,
                  "scipy": scipy_repeats, "compile": 1})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
