"""Tests of model.roads: deterministic profiles against closed forms, the ISO
8608 road against its PSD (Welch), CSV round trip, registry and validation."""

from __future__ import annotations

import inspect
import json
import re

import numpy as np
import pytest

from model.roads import iso8608, profiles as roads
from model.roads.profile import DEFAULT_WHEELBASE, RoadProfile, time_grid
from model.roads.iso8608 import ISO8608_GD_N0, iso8608_psd, iso8608_road
from model.roads.profiles import ROAD_NAMES, bump_road, make_road, sine_road, square_road, step_road
from model.roads.files import load_road_csv, save_road_csv
from model.verification.roads import height_correlations, naive_switch_misses, psd_ratios


def _central_difference(make, t, h=1e-6):
    """(height(t + h) - height(t - h)) / 2h, evaluating the road on shifted grids."""
    return (make(t + h).height - make(t - h).height) / (2 * h)


# --------------------------------------------------------------------------
# time grid and container
# --------------------------------------------------------------------------
def test_time_grid_points_and_step():
    t = time_grid(2.0, 0.001)
    assert t.size == 2001
    assert t[0] == 0.0
    assert t[-1] == pytest.approx(2.0, abs=1e-12)
    np.testing.assert_allclose(np.diff(t), 0.001, rtol=1e-9)
    # last point is the multiple of dt nearest to the duration
    assert time_grid(1.0, 0.3).size == 4


@pytest.mark.parametrize("duration, dt, match", [
    (float("nan"), 0.001, "duration must be finite, got nan"),
    (-1.0, 0.001, "duration must be positive, got -1.0"),
    (1.0, 0.0, "time step dt must be positive, got 0.0"),
    (1.0, float("inf"), "time step dt must be finite"),
    (0.0001, 0.001, "at least one time step"),
])
def test_time_grid_rejects_bad_input(duration, dt, match):
    with pytest.raises(ValueError, match=match):
        time_grid(duration, dt)


def test_profile_rejects_nan_naming_time_and_wheel():
    t = time_grid(2.0, 0.001)
    h = np.zeros((t.size, 4))
    h[1234, 2] = np.nan
    with pytest.raises(ValueError, match=r"road height has NaN at t = 1\.234 s, wheel 3"):
        RoadProfile(t, h, np.zeros_like(h), "x", {})
    r = np.zeros((t.size, 4))
    r[10, 0] = np.inf
    with pytest.raises(ValueError, match=r"road rate has inf at t = 0\.01 s, wheel 1"):
        RoadProfile(t, np.zeros_like(r), r, "x", {})


def test_profile_rejects_bad_grid_and_shapes():
    t = time_grid(1.0, 0.01)
    z = np.zeros((t.size, 4))
    with pytest.raises(ValueError, match="shape \\(N, 4\\) = \\(101, 4\\), got \\(101, 3\\)"):
        RoadProfile(t, z[:, :3], z[:, :3], "x", {})
    bumpy = t.copy()
    bumpy[50] += 0.003
    with pytest.raises(ValueError, match="uniformly spaced"):
        RoadProfile(bumpy, z, z, "x", {})
    backwards = t.copy()
    backwards[7] = backwards[6]
    with pytest.raises(ValueError, match="strictly increasing"):
        RoadProfile(backwards, z, z, "x", {})
    with pytest.raises(ValueError, match="JSON-serialisable"):
        RoadProfile(t, z, z, "x", {"f": object()})


def test_profile_arrays_are_read_only_copies():
    t = time_grid(1.0, 0.01)
    road = square_road(t)
    with pytest.raises(ValueError):
        road.height[0, 0] = 1.0
    t[:] = 0.0          # the caller's array does not alias the profile's
    assert road.t[-1] == pytest.approx(1.0)
    assert road.dt == pytest.approx(0.01)


# --------------------------------------------------------------------------
# square wave (docs/roads.md, the training road)
# --------------------------------------------------------------------------
def test_square_wave_period_amplitude_start_and_rate():
    f = 0.3334
    period = 1 / f
    t = time_grid(4 * period, period / 3000)
    road = square_road(t, amplitude=0.01, frequency=f)
    z = road.height
    assert road.name == "square"
    assert z.shape == (t.size, 4)
    assert np.all(z == z[:, :1])                 # four wheels in phase
    assert z[0, 0] == 0.01                       # starts at +A (first jump A from rest)
    assert set(np.unique(z)) == {-0.01, 0.01}
    assert np.all(road.rate == 0.0)              # impulse at the jumps ignored
    jumps = np.flatnonzero(np.diff(z[:, 0]))
    np.testing.assert_allclose(np.abs(np.diff(z[:, 0])[jumps]), 0.02)   # later jumps 2A
    # switches every half period
    np.testing.assert_allclose(np.diff(t[jumps + 1]), period / 2, rtol=1e-9)
    # periodic: one period later the same values
    np.testing.assert_array_equal(z[3000:, 0], z[:-3000, 0])


@pytest.mark.parametrize("frequency, per_period", [(0.3334, 3000), (0.3334, 1000),
                                                   (0.7, 3000), (0.3, 3000)])
def test_square_switches_exactly_on_aligned_grid(frequency, per_period):
    period = 1 / frequency
    t = time_grid(10 * period, period / per_period)
    z = square_road(t, 0.01, frequency).height[:, 0]
    k = np.arange(t.size)
    expected = np.where((k // (per_period // 2)) % 2 == 0, 0.01, -0.01)
    np.testing.assert_array_equal(z, expected)   # new value AT each switch instant


def test_naive_floor_would_miss_switches():
    """Why the tolerance exists: without it some grid points at switches keep
    the old value (so the test above can fail)."""
    assert naive_switch_misses(0.7, 10, 3000) > 0


def test_square_before_start_is_zero():
    t = np.arange(-100, 1001) * 0.001
    z = square_road(t, 0.02, 1.0).height[:, 0]
    assert np.all(z[:100] == 0.0)
    assert z[100] == 0.02


# --------------------------------------------------------------------------
# sine
# --------------------------------------------------------------------------
def test_sine_amplitude_period_and_rate():
    a, f = 0.05, 0.1
    t = time_grid(20.0, 0.001)
    road = sine_road(t, amplitude=a, frequency=f)
    z, r = road.height[:, 0], road.rate[:, 0]
    np.testing.assert_allclose(z, a * np.sin(2 * np.pi * f * t), atol=1e-15)
    np.testing.assert_allclose(r, 2 * np.pi * f * a * np.cos(2 * np.pi * f * t), atol=1e-15)
    assert z.max() == pytest.approx(a, rel=1e-6)
    assert z.min() == pytest.approx(-a, rel=1e-6)
    assert t[np.argmax(z)] == pytest.approx(0.25 / f, abs=1e-3)
    np.testing.assert_allclose(z[10000:], z[:-10000], atol=1e-14)         # period 10 s
    # rate is the derivative of the height
    np.testing.assert_allclose(np.gradient(z, t)[1:-1], r[1:-1], atol=1e-7)
    assert np.all(road.height == road.height[:, :1])


# --------------------------------------------------------------------------
# rear-wheel delay
# --------------------------------------------------------------------------
@pytest.mark.parametrize("maker", [
    lambda t, **kw: square_road(t, 0.01, 0.3334, **kw),
    lambda t, **kw: sine_road(t, 0.01, 0.5, **kw),
    lambda t, **kw: step_road(t, 0.01, 0.1, **kw),
])
def test_rear_wheels_delayed_by_wheelbase_over_speed(maker):
    t = time_grid(5.0, 0.001)
    wheelbase, speed = 2.5, 12.5                   # delay 0.2 s = 200 steps
    road = maker(t, wheelbase=wheelbase, speed=speed)
    shift = round(wheelbase / speed / 0.001)
    assert shift == 200
    front, rear = road.height[:, :2], road.height[:, 2:]
    np.testing.assert_allclose(rear[shift:], front[:-shift], atol=1e-14)
    np.testing.assert_allclose(road.rate[shift:, 2:], road.rate[:-shift, :2], atol=1e-12)
    assert np.all(rear[:shift] == 0.0)             # flat road before the rear wheels reach it
    assert np.any(front[:shift] != 0.0)
    assert road.settings["wheelbase"] == wheelbase and road.settings["speed"] == speed


def test_delay_needs_wheelbase_and_speed_together():
    t = time_grid(1.0, 0.01)
    with pytest.raises(ValueError, match="wheelbase and speed must be given together"):
        square_road(t, wheelbase=2.8)


# --------------------------------------------------------------------------
# step and bump
# --------------------------------------------------------------------------
def test_step_height_and_start():
    t = time_grid(2.0, 0.001)
    road = step_road(t, amplitude=0.03, start=0.5)
    z = road.height[:, 0]
    assert np.all(z[:500] == 0.0) and np.all(z[500:] == 0.03)
    assert np.all(road.rate == 0.0)
    left = step_road(t, 0.03, 0.5, side="left").height
    assert np.all(left[:, [1, 3]] == 0.0) and left[-1, 0] == left[-1, 2] == 0.03


def test_bump_peak_length_and_zero_outside():
    a, length, speed, start = 0.05, 5.0, 10.0, 0.5
    t = time_grid(2.0, 0.0005)
    road = bump_road(t, a, length, speed, start, wheelbase=None)
    z, r = road.height[:, 0], road.rate[:, 0]
    assert z.max() == pytest.approx(a, rel=1e-12)
    assert t[np.argmax(z)] == pytest.approx(start + 0.5 * length / speed, abs=1e-9)
    on = np.flatnonzero(z > 1e-12 * a)
    # lasts length/speed = 0.5 s in time: first and last positive samples one
    # step inside [start, start + length/speed]
    assert t[on[0]] == pytest.approx(start + 0.0005, abs=1e-9)
    assert t[on[-1]] == pytest.approx(start + length / speed - 0.0005, abs=1e-9)
    assert np.all(z[t < start] == 0.0) and np.all(z[t > start + length / speed] == 0.0)
    assert np.all(r[t < start] == 0.0) and np.all(r[t > start + length / speed] == 0.0)
    num = _central_difference(lambda tt: bump_road(tt, a, length, speed, start, wheelbase=None), t)
    np.testing.assert_allclose(num[:, 0], r, atol=1e-5 * r.max())   # O(h) at the ends
    assert np.all(road.height == road.height[:, :1])


def test_bump_rear_delay_by_default():
    t = time_grid(3.0, 0.001)
    road = bump_road(t, 0.05, 5.0, speed=DEFAULT_WHEELBASE / 0.25)   # 0.25 s delay
    assert road.settings["wheelbase"] == DEFAULT_WHEELBASE
    peak_front = t[np.argmax(road.height[:, 0])]
    peak_rear = t[np.argmax(road.height[:, 2])]
    assert peak_rear - peak_front == pytest.approx(0.25, abs=1e-3)
    np.testing.assert_allclose(road.height[250:, 3], road.height[:-250, 1], atol=1e-12)
    right = bump_road(t, 0.05, side="right").height
    assert np.all(right[:, [0, 2]] == 0.0) and right[:, 1].max() == pytest.approx(0.05, rel=1e-3)


# --------------------------------------------------------------------------
# ISO 8608 (docs/roads.md, ISO 8608 random road)
# --------------------------------------------------------------------------
SPEED = 20.0
DX = 0.1                      # spatial sample [m]; Nyquist 5 cycle/m > 2.83
LENGTH = 2000.0               # road length [m]


@pytest.fixture(scope="module")
def long_roads():
    """Class B on linear bins and class E on log bins, 2 km at 20 m/s."""
    t = time_grid(LENGTH / SPEED, DX / SPEED)
    return {(cls, sp): iso8608_road(t, cls, speed=SPEED, seed=1, n_waves=1000, spacing=sp)
            for cls, sp in (("B", "linear"), ("E", "log"))}


@pytest.mark.parametrize("iso_class, spacing", [("B", "linear"), ("E", "log")])
def test_iso8608_psd_matches_class_level(long_roads, iso_class, spacing):
    """Welch PSD of the time signal, converted to spatial frequency (n = f/v,
    G_d = v G_t): over 0.05..1.6 cycle/m the mean ratio to the class level is
    within 10 %, each octave's mean within 25 %, every Welch bin within a
    factor 1.5 (the measured values: docs/roads.md, from
    ``python -m model.verification roads``)."""
    wheels = psd_ratios(long_roads[(iso_class, spacing)], SPEED)
    assert len(wheels) == 4
    for w in wheels:
        assert abs(w["mean"] - 1.0) < 0.10
        assert len(w["octaves"]) == 5
        for octave in w["octaves"]:
            assert abs(octave - 1.0) < 0.25, w["octaves"]
        assert 1 / 1.5 < w["min"] <= w["max"] < 1.5
    # outside the band there is (almost) nothing
    assert wheels[-1]["outside"] < 1e-3


def test_iso8608_variance_matches_integral(long_roads):
    """Sample variance over 2 km vs G_d(n0) n0^2 (1/n_min - 1/n_max); the
    90 m longest wave makes a 2 km sample variance scatter (measured 1.00 and
    0.86), hence 25 %."""
    for (cls, _), road in long_roads.items():
        expected = ISO8608_GD_N0[cls] * 0.1**2 * (1 / 0.011 - 1 / 2.83)
        assert road.height[:, 0].var() == pytest.approx(expected, rel=0.25)


def test_iso8608_class_levels_are_geometric_means():
    assert ISO8608_GD_N0["A"] == pytest.approx(16e-6)
    assert ISO8608_GD_N0["C"] == pytest.approx(256e-6)
    assert ISO8608_GD_N0["H"] == pytest.approx(262144e-6)
    assert iso8608_psd(0.2, "c") == pytest.approx(256e-6 / 4)


def test_iso8608_left_right_uncorrelated(long_roads):
    for road in long_roads.values():
        # rates are nearly white in the band: a sharp test of independence
        assert abs(np.corrcoef(road.rate[:, 0], road.rate[:, 1])[0, 1]) < 0.1
        assert abs(np.corrcoef(road.height[:, 0], road.height[:, 1])[0, 1]) < 0.3
    # heights are dominated by the longest waves, so judge them over seeds
    corr = height_correlations(seeds=20, length=1000.0, n_waves=300)
    assert len(corr) == 20 and abs(np.mean(corr)) < 0.1
    t = time_grid(1000 / SPEED, DX / SPEED)
    same = iso8608_road(t, "C", seed=3, n_waves=300, tracks="identical")
    np.testing.assert_array_equal(same.height[:, 0], same.height[:, 1])


def test_iso8608_seed_reproducible():
    t = time_grid(5.0, 0.001)
    a = iso8608_road(t, "C", seed=7, n_waves=200)
    b = iso8608_road(t, "C", seed=7, n_waves=200)
    c = iso8608_road(t, "C", seed=8, n_waves=200)
    np.testing.assert_array_equal(a.height, b.height)
    np.testing.assert_array_equal(a.rate, b.rate)
    assert np.max(np.abs(a.height - c.height)) > 1e-3


def test_iso8608_rear_delay_and_rate():
    dt = 0.001
    speed = DEFAULT_WHEELBASE / (150 * dt)           # delay = 150 steps
    t = time_grid(3.0, dt)
    road = iso8608_road(t, "D", speed=speed, seed=2, n_waves=300)
    np.testing.assert_allclose(road.height[150:, 2:], road.height[:-150, :2], atol=1e-12)
    np.testing.assert_allclose(road.rate[150:, 2:], road.rate[:-150, :2], atol=1e-9)
    # analytic rate equals a central difference of the height (step h = 1 us)
    num = _central_difference(lambda tt: iso8608_road(tt, "D", speed=speed, seed=2, n_waves=300), t)
    np.testing.assert_allclose(num, road.rate, atol=1e-6 * np.abs(road.rate).max())
    # and the blocked evaluation equals the plain cosine sum
    plain = iso8608._cosine_sum(0.0, dt, 7, np.array([3.0, 50.0]), np.array([[1 + 2j], [0.5j]]))
    tt = np.arange(7) * dt
    direct = (np.cos(3 * tt) - 2 * np.sin(3 * tt) - 0.5 * np.sin(50 * tt))
    np.testing.assert_allclose(plain[:, 0], direct, atol=1e-13)


def test_iso8608_fade_in_starts_flat():
    t = time_grid(4.0, 0.001)
    road = iso8608_road(t, "C", seed=0, n_waves=200, fade_in=1.0)
    plain = iso8608_road(t, "C", seed=0, n_waves=200)
    assert np.all(road.height[0] == 0.0) and np.all(road.rate[0] == 0.0)
    np.testing.assert_array_equal(road.height[2000:, :2], plain.height[2000:, :2])
    num = _central_difference(lambda tt: iso8608_road(tt, "C", seed=0, n_waves=200, fade_in=1.0), t)
    np.testing.assert_allclose(num, road.rate, atol=1e-6 * np.abs(road.rate).max())


@pytest.mark.parametrize("kwargs, match", [
    ({"iso_class": "J"}, "class must be one of the letters A..H"),
    ({"iso_class": 3}, "class must be one of the letters A..H"),
    ({"speed": 0.0}, "speed must be positive, got 0.0 m/s"),
    ({"speed": float("nan")}, "speed must be finite, got nan"),
    ({"band": (2.83, 0.011)}, "band must be increasing"),
    ({"band": (-0.1, 2.0)}, "band lower limit n_min must be positive"),
    ({"band": 3.0}, "band must be a pair"),
    ({"seed": -1}, "seed must be an integer >= 0"),
    ({"n_waves": 0}, "n_waves must be an integer >= 1"),
    ({"spacing": "cubic"}, "spacing must be one of"),
])
def test_iso8608_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        iso8608_road(time_grid(1.0, 0.001), **kwargs)


def test_iso8608_warns_when_grid_aliases_the_band():
    with pytest.warns(RuntimeWarning, match="Nyquist"):
        iso8608_road(time_grid(1.0, 0.01), "C", speed=20.0, n_waves=50)


# --------------------------------------------------------------------------
# CSV
# --------------------------------------------------------------------------
def test_csv_round_trip_exact(tmp_path):
    t = time_grid(2.0, 0.001)
    road = iso8608_road(t, "C", seed=4, n_waves=100)
    path = save_road_csv(road, tmp_path / "road.csv")
    back = load_road_csv(path)
    np.testing.assert_array_equal(back.t, road.t)
    np.testing.assert_array_equal(back.height, road.height)
    np.testing.assert_array_equal(back.rate, road.rate)
    assert back.name == "csv"
    assert back.settings["rates"] == "file"
    assert back.settings["source_name"] == "random"
    assert back.settings["source_settings"] == road.settings


def test_csv_without_rates_uses_gradient(tmp_path):
    t = time_grid(10.0, 0.001)
    road = sine_road(t, 0.02, 0.5)
    path = tmp_path / "heights.csv"
    np.savetxt(path, np.column_stack([t, road.height]), delimiter=",", fmt="%.17g",
               header="t,z1,z2,z3,z4", comments="")
    back = load_road_csv(path)
    assert back.settings["rates"] == "gradient"
    np.testing.assert_allclose(back.rate[1:-1], road.rate[1:-1], atol=1e-6)


def test_csv_rejects_nan_and_missing_columns(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("t,z1,z2,z3,z4\n0,0,0,0,0\n0.1,0,0,nan,0\n0.2,0,0,0,0\n")
    with pytest.raises(ValueError, match=r"column z3 has nan at t = 0\.1 s, line 3"):
        load_road_csv(path)
    path.write_text("t,z1,z2,z4\n0,0,0,0\n0.1,0,0,0\n")
    with pytest.raises(ValueError, match="missing column\\(s\\) z3"):
        load_road_csv(path)
    path.write_text("t,z1,z2,z3,z4\n0,0,0,0,0\n0.1,0,zero,0,0\n")
    with pytest.raises(ValueError, match="line 3, column z2: not a number: 'zero'"):
        load_road_csv(path)
    with pytest.raises(ValueError, match="does not exist"):
        load_road_csv(tmp_path / "nope.csv")


# --------------------------------------------------------------------------
# registry and validation
# --------------------------------------------------------------------------
def test_make_road_unknown_name_lists_valid_names():
    with pytest.raises(ValueError) as err:
        make_road("gravel", time_grid(1.0, 0.01))
    msg = str(err.value)
    assert "'gravel'" in msg
    for name in ROAD_NAMES:
        assert name in msg
    assert set(ROAD_NAMES) == {"square", "sine", "step", "bump", "random"}


def test_make_road_unknown_keyword_lists_valid_keywords():
    with pytest.raises(ValueError, match="does not take 'amp'; valid keywords: amplitude"):
        make_road("square", time_grid(1.0, 0.01), amp=0.02)


@pytest.mark.parametrize("name, kwargs", [
    ("square", {"amplitude": 0.02, "wheelbase": 2.8, "speed": 14.0}),
    ("sine", {"frequency": 0.5}),
    ("step", {"start": 0.2, "side": "left"}),
    ("bump", {"amplitude": 0.08}),
    ("random", {"iso_class": "d", "n_waves": 100, "seed": 5}),
])
def test_make_road_rebuilds_from_settings(name, kwargs):
    t = time_grid(2.0, 0.002)
    road = make_road(name, t, **kwargs)
    assert road.name == name
    json.dumps(road.settings)
    again = make_road(road.name, road.t, **road.settings)
    np.testing.assert_array_equal(again.height, road.height)
    np.testing.assert_array_equal(again.rate, road.rate)


@pytest.mark.parametrize("func", [square_road, sine_road, step_road, bump_road])
def test_nan_amplitude_rejected(func):
    with pytest.raises(ValueError, match="amplitude must be finite, got nan"):
        func(time_grid(1.0, 0.01), amplitude=float("nan"))


@pytest.mark.parametrize("call, match", [
    (lambda t: square_road(t, frequency=0.0), "frequency must be positive, got 0.0 Hz"),
    (lambda t: sine_road(t, amplitude="big"), "amplitude must be a real number \\[m\\], got 'big'"),
    (lambda t: bump_road(t, length=-1.0), "bump length must be positive, got -1.0 m"),
    (lambda t: bump_road(t, side="middle"), "side must be one of"),
    (lambda t: step_road(t, start=float("inf")), "start must be finite, got inf s"),
    (lambda t: square_road(np.ones((3, 2))), "time t must be 1-D"),
    (lambda t: square_road([0.0]), "at least 2 samples"),
])
def test_bad_arguments_rejected_with_clear_message(call, match):
    with pytest.raises(ValueError, match=match):
        call(time_grid(1.0, 0.01))


@pytest.mark.parametrize("road", [square_road, sine_road])
def test_frequencies_the_step_grid_cannot_represent_are_refused(road):
    from model.roads.profiles import check_road_frequency
    t = time_grid(1.0, 0.001)
    assert road(t, frequency=100.0).settings["frequency"] == 100.0  # ten steps per period
    with pytest.raises(ValueError, match=r"^frequency 100\.1 Hz is above 100 Hz, the most a time "
                                         r"step of 0\.001 s represents \(0\.2 of its Nyquist "
                                         r"limit 1/\(2 h\) = 500 Hz, 10 steps per period"):
        road(t, frequency=100.1)
    with pytest.raises(ValueError, match=r"^frequency 1e-300 Hz is below 1e-06 Hz \(a period "
                                         r"longer than 1e\+06 s\)$"):
        road(t, frequency=1e-300)
    assert check_road_frequency(1e-6, 1e-3) == 1e-6 and check_road_frequency(1e4, 1e-5) == 1e4


def test_default_wheelbase_is_the_vehicle_one():
    from model.parameters import Vehicle
    assert DEFAULT_WHEELBASE == Vehicle().wheelbase == pytest.approx(2.814, abs=1e-12)


def test_every_road_module_is_reachable_from_model_roads():
    """The road modules' public names are all in the model.roads namespace, each from the one
    module that defines it."""
    import model.roads as namespace
    from model.roads import files as road_files, profile as road_profile
    homes = {}
    for module in (roads, iso8608, road_files, road_profile):
        for name in module.__all__:
            assert name not in homes, f"{name} in {homes.get(name)} and {module.__name__}"
            homes[name] = module.__name__
            assert name in namespace.__all__ and getattr(namespace, name) is getattr(module, name)


@pytest.mark.parametrize("module", ["profiles", "iso8608", "files", "profile"])
def test_public_functions_document_every_parameter(module):
    import importlib
    mod = importlib.import_module(f"model.roads.{module}")
    for name in mod.__all__:
        obj = getattr(mod, name)
        if not callable(obj) or isinstance(obj, type):
            continue
        doc = inspect.getdoc(obj) or ""
        for param in inspect.signature(obj).parameters:
            if param == "kwargs":
                continue
            assert re.search(rf"^\s*{param}\b.*:|^\s*\w+, {param} :|^\s*{param}, \w+ :",
                             doc, re.M), f"{name}: parameter {param!r} undocumented"
