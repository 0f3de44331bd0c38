"""Tune the ABCF controller on an objective of your own with ``tuning.minimize``, compare, export.

Two scale factors of the paper's Table 3 centres (the four corners, the seat) are tuned by
the bee colony on a cost of our own, the eq. 20 displacement cost plus a price on the seat's
acceleration, both over the passive vehicle's; the result is a ``scipy.optimize.OptimizeResult``
whose ``success`` says whether the colony converged (docs/abc.md). The tuned controllers
are compared with Table 3 and the passive vehicle on the training road and on a bump, and
exported: the comparison as JSON, the five controllers as MATLAB ``.fis`` files and as
``controllers.json`` (docs/export.md).

    python examples/tune_compare_export.py                     # 3 food sources, 2 cycles
    python examples/tune_compare_export.py --food-sources 10 --cycles 20 --periods 1
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import model
import tuning
from model.workbench.files import write_json


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=float, default=0.3,
                        help="periods of the training road (3 s each; default 0.3)")
    parser.add_argument("--food-sources", type=int, default=3, help="ABC food sources")
    parser.add_argument("--cycles", type=int, default=2, help="ABC cycles")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("reports/examples/tune_compare_export"))
    args = parser.parse_args(argv)
    parameters = model.Parameters()
    road = model.training_road(periods=args.periods)

    settings = model.ClosedLoopSettings()
    abcf = model.Simulator(active=True, controller=model.abcf_controller(settings.plant(),
                                                                          settings))
    passive = model.Simulator(active=False)
    table3 = np.asarray(model.TABLE3, float)

    def measures(run) -> tuple[float, float]:
        ride = model.ride_metrics(run, parameters)
        return ride["cost"]["J_eq20_m2"], ride["acceleration"]["seat"]["rms_m_s2"]

    J_passive, seat_passive = measures(passive.run(road, parameters))

    def centres_of(x: np.ndarray) -> np.ndarray:
        return table3 * np.array([x[0]] * 4 + [x[1]])[:, None]

    def cost(x: np.ndarray) -> float:  # our own objective, dimensionless
        run = abcf.run(road, parameters, theta=model.pack_theta(centres_of(x), settings.gains()))
        J, seat = measures(run)
        return J / J_passive + 0.5 * seat / seat_passive

    res = tuning.minimize(cost, [(0.2, 2.0), (0.2, 2.0)], seed=args.seed,
                          pop_size=args.food_sources, iterations=args.cycles)
    print(f"scale factors {np.round(res.x, 3)}: cost {res.fun:.4f} after {res.nit} cycles, "
          f"{res.nfev} simulations; success {res.success}: {res.message}")

    # compare: passive, Table 3 and the tuned centres on the training road and a bump
    tuned = centres_of(res.x)
    bump = model.bump_road(np.arange(0.0, 1.5, model.training_road(periods=0.1).dt),
                           amplitude=0.05)
    rows = {}
    for name, centres in (("passive", None), ("ABCF Table 3", table3), ("ABCF tuned", tuned)):
        for label, r in (("training", road), ("bump", bump)):
            run = passive.run(r, parameters) if centres is None else abcf.run(
                r, parameters, theta=model.pack_theta(centres, settings.gains()))
            J, seat = measures(run)
            rows[f"{name}, {label}"] = {"J_eq20_m2": J, "seat_rms_m_s2": seat}
            print(f"{name:13s} {label:9s} J {J:.4g} m^2, seat {seat:.3f} m/s^2 RMS")

    # export: the comparison, and the tuned controllers for MATLAB and as JSON
    write_json(args.out / "comparison.json",
               {"objective": "J/J_passive + 0.5 seat/seat_passive", "x": res.x,
                "fun": res.fun, "success": res.success, "message": res.message,
                "nfev": res.nfev, "rows": rows})
    controllers = tuning.ControllerSet(tuned, settings.gains(), settings,
                                       source="examples/tune_compare_export.py")
    written = (tuning.write_export(args.out / "fis", controllers, "fis")
               + tuning.write_export(args.out / "json", controllers, "json"))
    print("wrote", args.out / "comparison.json", *[p.name for p in written])
    return {"result": res, "rows": rows, "files": written}


if __name__ == "__main__":
    main()
