"""Build the vehicle, simulate it passive, active and under the paper's ABCF controller.

The first step of the notebook workflow (docs/api.md): the paper's parameters, one changed;
the training road (the paper's square wave on all four wheels); three simulations; the ride
measures of each, and the body displacement at corner 1 written as CSV.

    python examples/simulate.py                      # 0.3 periods of the road, about 1 s
    python examples/simulate.py --periods 3 --out reports/examples/simulate
"""

from __future__ import annotations

import argparse
from pathlib import Path

import model
from model.workbench.files import write_csv


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=float, default=0.3,
                        help="periods of the training road (3 s each; default 0.3)")
    parser.add_argument("--out", type=Path, default=Path("reports/examples/simulate"))
    args = parser.parse_args(argv)

    # the vehicle: the paper's parameters, with a heavier body
    parameters = model.Parameters().with_overrides({"M_s": 1200.0})
    road = model.training_road(periods=args.periods)

    # three vehicles: passive, active with zero force command, ABCF with Table 3
    settings = model.ClosedLoopSettings()
    abcf = model.abcf_controller(settings.plant(), settings)
    theta = model.pack_theta(model.TABLE3, settings.gains())
    runs = {
        "passive": model.Simulator(active=False).run(road, parameters),
        "active, open loop": model.Simulator(active=True).run(road, parameters),
        "ABCF (Table 3)": model.Simulator(active=True, controller=abcf).run(
            road, parameters, theta=theta),
    }

    J = {}
    for name, run in runs.items():
        ride = model.ride_metrics(run, parameters)
        J[name] = ride["cost"]["J_eq20_m2"]
        print(f"{name:18s} J (eq. 20) = {J[name]:.4g} m^2, seat acceleration "
              f"{ride['acceleration']['seat']['rms_m_s2']:.3f} m/s^2 RMS")
    path = write_csv(args.out / "corner1_body.csv",
                     {"t_s": runs["passive"].t,
                      **{f"z_s1_m {name}": run.output("z_s1") for name, run in runs.items()}})
    print(f"wrote {path}")
    return J


if __name__ == "__main__":
    main()
