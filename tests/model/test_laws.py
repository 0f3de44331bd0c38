"""Feedback laws of other forms as the closed loop's Controller (model.laws.as_controller)."""

from __future__ import annotations

import math

import casadi as ca
import control
import numpy as np
import pytest

from analysis.contenders import Contender
from model.compute.compiled import CompileOptions
from model.dynamics import build_plant
from model.integrator import Controller, make_stepper
from model.laws import as_controller
from model.roads.profiles import training_road
from model.simulation import Simulator

PLANT = build_plant(True)
POINTS = [f"z_s{k}" for k in range(1, 6)]
FORCES = [f"F_d{k}" for k in range(1, 6)]
GAIN = -1500.0 * np.eye(5) + 100.0 * np.eye(5, k=1)  # [N/m], body displacement feedback


def _measurements(seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).normal(0.0, 0.01, len(PLANT.measurement_names))


def _expected(m: np.ndarray) -> np.ndarray:
    return GAIN @ m[[PLANT.measurement_index(n) for n in POINTS]]


def _apply(ctrl: Controller, m: np.ndarray, theta=None) -> np.ndarray:
    return np.array(ctrl.law(m, ctrl.theta if theta is None else theta)).ravel()


def _by_callable(m):
    return GAIN @ np.array([m[PLANT.measurement_index(n)] for n in POINTS])


def _by_function():
    m = ca.SX.sym("m", len(PLANT.measurement_names))
    return ca.Function("gain", [m], [ca.vertcat(*_by_callable(m))])


def _by_lti():
    return control.ss([], [], [], GAIN, inputs=POINTS, outputs=FORCES, name="static gain")


@pytest.mark.parametrize("law", [_by_callable, _by_function(), _by_lti()],
                         ids=["callable", "casadi", "lti"])
def test_every_form_gives_the_same_law(law):
    ctrl = as_controller(law, PLANT)
    assert isinstance(ctrl, Controller) and ctrl.law.size1_out(0) == PLANT.nu
    for seed in range(3):
        m = _measurements(seed)
        np.testing.assert_allclose(_apply(ctrl, m), _expected(m), rtol=1e-14, atol=1e-12)
    assert as_controller(ctrl, PLANT) is ctrl


def test_an_lti_gain_is_tunable_and_labels_reorder():
    ctrl = as_controller(_by_lti(), PLANT)
    assert ctrl.theta == tuple(GAIN.ravel()) and ctrl.n_theta == 25
    m = _measurements()
    np.testing.assert_allclose(_apply(ctrl, m, 2 * GAIN.ravel()), 2 * _expected(m), rtol=1e-14)
    # outputs labelled in another order land on their plant inputs; an unlabelled gain
    # takes every measurement in order; a static transfer function is a gain
    swapped = control.ss([], [], [], GAIN[::-1], inputs=POINTS, outputs=FORCES[::-1])
    np.testing.assert_allclose(_apply(as_controller(swapped, PLANT), m), _expected(m), rtol=1e-14)
    full = np.zeros((5, len(PLANT.measurement_names)))
    full[:, [PLANT.measurement_index(n) for n in POINTS]] = GAIN
    np.testing.assert_allclose(_apply(as_controller(control.ss([], [], [], full), PLANT), m),
                               _expected(m), rtol=1e-14)
    tf = control.tf([[[g] for g in row] for row in full.tolist()],
                    [[[1.0]] * full.shape[1]] * 5)
    np.testing.assert_allclose(_apply(as_controller(tf, PLANT), m), _expected(m), rtol=1e-14)


def test_a_parametrised_callable_and_function_take_theta():
    law = as_controller(lambda m, th: th[0] * ca.vertcat(*_by_callable(m)), PLANT, theta=[1.0])
    m = _measurements()
    np.testing.assert_allclose(_apply(law, m, [3.0]), 3 * _expected(m), rtol=1e-14)
    ms, th = ca.SX.sym("m", len(PLANT.measurement_names)), ca.SX.sym("k", 2)
    fun = ca.Function("two", [ms, th], [ca.vertcat(th[0] * ms[0], th[1], 0, 0, 0)])
    ctrl = as_controller(fun, PLANT, theta=(2.0, -4.0))
    assert ctrl.n_theta == 2
    np.testing.assert_allclose(_apply(ctrl, m), [2 * m[0], -4.0, 0, 0, 0])


def test_a_wrapped_law_closes_the_loop_of_a_simulator_and_a_contender(active_sim):
    road = training_road(periods=0.03)
    vm = CompileOptions(enabled=False)
    a = Simulator(active=True, controller=_by_lti(), compile=vm).run(road)
    b = Simulator(active=True, controller=_by_callable, compile=vm).run(road)
    np.testing.assert_array_equal(a.states, b.states)
    assert np.max(np.abs(a.states - active_sim.run(road).states)) > 1e-6  # the law acts
    c = Contender("mine", active=True, controller=_by_callable)
    assert isinstance(c.controller, Controller) and c.controller.n_theta == 0


@pytest.mark.parametrize("law,error,message", [
    (control.ss(-1.0, 1.0, 1.0, 0.0), ValueError, "has 1 states"),
    (control.ss([], [], [], np.ones((5, 2)), inputs=["z_s1", "spin"], outputs=FORCES),
     ValueError, "inputs spin are no measurement"),
    (control.ss([], [], [], np.ones((5, 3))), ValueError, "3 unlabelled inputs"),
    (lambda m: [1.0 if m[0] > 0 else 0.0] * 5, TypeError, "cannot be traced with CasADi"),
    (lambda m: [math.tanh(m[0])] * 5, TypeError, "float\\(\\) and math functions of a symbol"),
    (lambda m: [m[0]] * 4, ValueError, "returns 4 values; the plant takes 5 inputs"),
    (ca.Function("f", [ca.SX.sym("m", 3)], [ca.SX.zeros(5)]), ValueError, "first input"),
    (3.0, TypeError, "a controller must be"),
])
def test_what_does_not_fit_is_refused_in_words(law, error, message):
    with pytest.raises(error, match=message):
        as_controller(law, PLANT)


def test_parameters_are_given_when_the_law_takes_them():
    ms, th = ca.SX.sym("m", len(PLANT.measurement_names)), ca.SX.sym("k", 2)
    fun = ca.Function("two", [ms, th], [ca.vertcat(th[0], th[1], 0, 0, 0)])
    with pytest.raises(ValueError, match="takes 2 parameters: give their default"):
        as_controller(fun, PLANT)
    with pytest.raises(ValueError, match="takes 2 parameters, theta has 1"):
        as_controller(fun, PLANT, theta=[1.0])
    with pytest.raises(ValueError, match="parameters are its gain"):
        as_controller(_by_lti(), PLANT, theta=[1.0])


def test_the_stepper_itself_asks_for_a_wrapped_law():
    with pytest.raises(TypeError, match=r"wrap .* with model.as_controller\(law, plant\)"):
        make_stepper(PLANT, _by_lti())
