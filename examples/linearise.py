"""Linearise the vehicle to python-control, read its modes, close the loop with a static gain.

The linear model at rest is a named ``control.StateSpace`` (analysis.linear_system); its modes
give the body's natural frequencies. A body-displacement feedback designed as a python-control
static gain (inputs: measurements by name; outputs: the actuators' force commands) is given
to the nonlinear simulator as it is (model.as_controller wraps it), and its eq. 20 cost is
compared with the passive vehicle's. The linear model is written as ``.mat`` for MATLAB.

    python examples/linearise.py
    python examples/linearise.py --gain 4000 --out reports/examples/linearise
"""

from __future__ import annotations

import argparse
from pathlib import Path

import control
import numpy as np

import analysis
import model


def main(argv: list[str] | None = None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=float, default=0.3,
                        help="periods of the training road (3 s each; default 0.3)")
    parser.add_argument("--gain", type=float, default=2000.0,
                        help="body displacement feedback [N/m] (default 2000)")
    parser.add_argument("--out", type=Path, default=Path("reports/examples/linearise"))
    args = parser.parse_args(argv)
    parameters = model.Parameters()

    # the linear models, and the modes of the passive one
    passive_plant, active_plant = model.build_plant(active=False), model.build_plant(active=True)
    linear = analysis.linear_system(passive_plant, parameters)
    print(f"{linear.name}: {linear.nstates} states, {linear.ninputs} inputs, "
          f"{linear.noutputs} outputs")
    modes = analysis.modal_table(linear)
    body = {m["dominant"]: float(m["frequency_hz"]) for m in modes
            if m["dominant"] in ("z_c", "pitch", "roll")}
    print("body modes [Hz]:", {k: round(v, 2) for k, v in body.items()})
    mat = analysis.write_linear_system(analysis.linear_system(active_plant, parameters),
                                       args.out / "active_linear.mat")
    print(f"wrote {mat}")

    # a static gain F_d,i = -gain z_s,i as a python-control system
    points = [f"z_s{k}" for k in range(1, 6)]
    gain = control.ss([], [], [], -args.gain * np.eye(5), inputs=points,
                      outputs=list(active_plant.input_names), name="body_feedback")
    road = model.training_road(periods=args.periods)
    J = {"passive": model.ride_metrics(model.Simulator(active=False).run(road, parameters),
                                       parameters)["cost"]["J_eq20_m2"],
         "static gain": model.ride_metrics(
             model.Simulator(active=True, controller=gain).run(road, parameters),
             parameters)["cost"]["J_eq20_m2"]}
    print(f"J (eq. 20): passive {J['passive']:.4g} m^2, gain {args.gain:g} N/m "
          f"{J['static gain']:.4g} m^2")
    return J


if __name__ == "__main__":
    main()
