"""Parameter defaults, validation and overrides."""

import math

import numpy as np
import pytest

from model.parameters import Hydraulics, Parameters, Uncertainty, Vehicle, flat_names
from model.overrides import load_toml, parse_assignments


def test_defaults_are_the_papers_appendix():
    v = Vehicle()
    assert v.M_s == 1460 and v.J_x == 460 and v.J_y == 2460
    assert v.k_s == (19960, 19960, 17500, 17500, 100000)
    assert v.c_s == (1290, 1290, 1620, 1620, 500)
    assert v.k_t == (175500,) * 4 and v.c_t == (14.6,) * 4
    assert (v.l1, v.l2, v.l_s, v.b, v.b_s, v.zeta) == (1.011, 1.803, 0.234, 1.51, 0.375, 0.1)


def test_hydraulic_consequences_of_spec_section_4():
    h = Hydraulics()
    assert h.max_force == pytest.approx(3.46e3, rel=2e-3)
    # force slew rate per metre of valve opening at P_L = 0
    assert h.A_p * h.gamma * math.sqrt(h.P_s) == pytest.approx(1.66e9, rel=5e-3)  # docs/model.md rounds to 3 digits
    # stiffness of the locked actuator (Maxwell element)
    assert h.sigma * h.A_p**2 == pytest.approx(5.07e6, rel=2e-3)


def test_static_tyre_loads_match_spec():
    np.testing.assert_allclose(Vehicle().static_tyre_loads, [4981, 4981, 2921, 2921], atol=1.0)


def test_arms_follow_spec_section_1():
    v = Vehicle()
    np.testing.assert_allclose(v.roll_arms, [-0.755, 0.755, -0.755, 0.755, -0.375])
    np.testing.assert_allclose(v.pitch_arms, [1.011, 1.011, -1.803, -1.803, -0.234])


@pytest.mark.parametrize("cls,kwargs,match", [
    (Vehicle, {"M_s": -3.0}, "sprung mass M_s must be positive, got -3.0 kg"),
    (Vehicle, {"M_s": float("nan")}, "must be finite"),
    (Vehicle, {"M_us": (40, 40, 35.5, 35.5)}, "M_us must have 5 entries"),
    (Vehicle, {"c_s": (1, 1, 1, -1, 1)}, "c_s4 must be non-negative"),
    (Hydraulics, {"P_s": 0.0}, "supply pressure P_s must be positive"),
    (Hydraulics, {"mu": -1.0}, "friction mu must be non-negative"),
    (Uncertainty, {"spring_factor": 0.0}, "spring_factor must be positive"),
])
def test_non_physical_values_are_rejected(cls, kwargs, match):
    with pytest.raises(ValueError, match=match):
        cls(**kwargs)


def test_flat_names_and_vector_agree():
    p = Parameters()
    flat = p.to_flat()
    assert tuple(flat) == flat_names()
    np.testing.assert_array_equal(p.to_vector(), list(flat.values()))
    assert {"k_s1", "M_us5", "k_t4", "A_p", "mu", "spring_factor"} <= set(flat)


def test_overrides_change_only_what_they_name():
    p = Parameters().with_overrides({"k_s1": 21000, "k_s3": 18000, "mu": 50, "damper_factor": 1.2})
    assert p.vehicle.k_s == (21000, 19960, 18000, 17500, 100000)
    assert p.hydraulics.mu == 50 and p.uncertainty.damper_factor == 1.2
    assert p.vehicle.M_s == 1460


def test_unknown_override_lists_valid_names():
    with pytest.raises(ValueError, match=r"unknown parameter 'k_s9'; valid names are: M_s, J_x"):
        Parameters().with_overrides({"k_s9": 1.0})
    with pytest.raises(ValueError, match="unknown parameter 'bogus'"):
        parse_assignments(["bogus=3"])


def test_override_validates_value():
    with pytest.raises(ValueError, match="M_us2 must be positive"):
        Parameters().with_overrides({"M_us2": -1})


def test_parse_assignments():
    assert parse_assignments(["k_s1=21000", " mu = 1e2"]) == {"k_s1": 21000.0, "mu": 100.0}
    with pytest.raises(ValueError, match="NAME=VALUE"):
        parse_assignments(["k_s1"])
    with pytest.raises(ValueError, match="is not a number"):
        parse_assignments(["k_s1=abc"])


def test_toml_overrides(tmp_path):
    f = tmp_path / "car.toml"
    f.write_text("M_s = 1500\n[hydraulics]\nmu = 40.0\n")
    assert load_toml(f) == {"M_s": 1500.0, "mu": 40.0}
    f.write_text("nonsense = 1\n")
    with pytest.raises(ValueError, match="unknown parameter 'nonsense'"):
        load_toml(f)
    f.write_text("M_s = 'heavy'\n")
    with pytest.raises(ValueError, match="must be a number"):
        load_toml(f)
    with pytest.raises(ValueError, match="does not exist"):
        load_toml(tmp_path / "missing.toml")


def test_config_with_byte_order_mark_is_read(tmp_path):
    from model.overrides import load_toml
    path = tmp_path / "p.toml"
    path.write_bytes("\ufeffk_s1 = 21000\n".encode())
    assert load_toml(path) == {"k_s1": 21000.0}


def test_config_read_is_capped(tmp_path):
    from model.workbench.reading import MAX_CONFIG_BYTES, read_text_file
    path = tmp_path / "big.toml"
    path.write_bytes(b"#" * (MAX_CONFIG_BYTES + 1))
    with pytest.raises(ValueError, match="larger than"):
        read_text_file(path, "config file")
    path.write_bytes(b"#" * MAX_CONFIG_BYTES)
    assert len(read_text_file(path, "config file")) == MAX_CONFIG_BYTES


def test_a_config_that_is_a_pipe_is_refused_without_waiting(tmp_path):
    import os

    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match="is not a regular file \\(a pipe\\)"):
        load_toml(fifo)  # open() would block until a writer came


@pytest.mark.parametrize("text", ["a = " + "[" * 5000 + "]" * 5000,
                                  "[v]\nM_s = " + "{a = " * 2000 + "1" + "}" * 2000])
def test_a_deeply_nested_config_is_one_line_naming_the_file(tmp_path, text):
    f = tmp_path / "deep.toml"
    f.write_text(text)
    with pytest.raises(ValueError, match=f"^config file {f} is nested \\d+ levels deep"):
        load_toml(f)


@pytest.mark.parametrize("text,where", [
    ("[vehicle]\nk_s1 = 21000\n[springs]\nk_s1 = 30000\n", r"\(\[vehicle\] and \[springs\]\)"),
    ("k_s1 = 21000\n[a.b]\nk_s1 = 30000\n", r"\(the top level and \[a\.b\]\)"),
])
def test_a_parameter_given_in_two_tables_is_refused_naming_both(tmp_path, text, where):
    f = tmp_path / "twice.toml"
    f.write_text(text)
    with pytest.raises(ValueError, match=f"^config file {f}: k_s1 is given twice {where}; "
                                         "give each parameter once$"):
        load_toml(f)
    f.write_text("[vehicle]\nk_s1 = 21000\n[springs]\nk_s2 = 30000\n")
    assert load_toml(f) == {"k_s1": 21000.0, "k_s2": 30000.0}
