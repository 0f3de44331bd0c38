"""The blocks of docs/lqr.md rendered from synthetic summaries."""

from __future__ import annotations

from analysis.published.blocks import find_block
from analysis.published.lqr_blocks import eigenvalue_text

_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}


def _mode(re, im, dominant, share=0.5):
    mag = (re * re + im * im) ** 0.5
    return {"eigenvalue": [re, im], "frequency_hz": mag / 6.283185307179586,
            "damping": -re / mag, "dominant": dominant, "share": share}


def _plants():
    passive = [_mode(-1.0, 6.0, "z_c", 0.69), _mode(-3.0, 8.0, "roll"), _mode(-3.0, 33.0, "z_us5"),
               _mode(-16.0, 67.0, "z_us1")]
    active = [_mode(-5.0, 0.0, "pitch"), _mode(-4.0, 5.0, "z_c"), _mode(-55.0, 26.0, "z_us2"),
              _mode(-1001.0, 0.0, "p_L1"), _mode(-1001.0, 0.0, "p_L2")]
    return {"linear_plants": {**_META, "results": {"plants": {
        "passive": {"states": 16, "inputs": 10, "outputs": 78, "modes": passive},
        "active_force": {"states": 21, "inputs": 15, "outputs": 123, "modes": active},
        "active_force_lag": {"states": 26, "inputs": 15, "outputs": 123, "modes": []}}}}}


def test_eigenvalue_text():
    assert eigenvalue_text([-1.11345, 6.08512]) == "-1.113 +- 6.085j"
    assert eigenvalue_text([-1001.0, 0.0]) == "-1001"


def test_the_sizes_name_every_plant_linearised():
    text = find_block("linear_sizes").render(_plants())
    assert text.startswith("Linearised at rest: passive: 16 states, 10 inputs, 78 outputs; "
                           "active, force actuator: 21 states")
    assert "with the valve lag (`--valve-lag`): 26 states" in text
    assert "valve actuator:" not in text          # not in the summary, not rendered


def test_the_passive_modes_are_named_by_their_dominant_coordinate():
    rows = find_block("passive_modes").render(_plants()).splitlines()
    assert rows[2] == "| body heave | -1 +- 6j | 0.968 | 0.164 | z_c (0.69) |"
    assert [r.split(" | ")[0] for r in rows[3:]] == ["| body roll", "| seat", "| wheel hop FL"]


def test_the_active_modes_compare_the_body_damping_and_place_the_force_loop():
    text = find_block("active_modes").render(_plants())
    assert "damping ratios 0.62 to 1.00 (1 of them real)" in text
    assert "against 0.16 to 0.35 for the passive plant" in text
    assert "the 2 modes dominated by a load pressure sit at -1001 1/s" in text


def _row(scale):
    row = {}
    for i, o in enumerate(("z_s1", "z_s2", "z_s3", "z_s4", "z_us5")):
        row[f"{o} ISE [m^2 s]"] = scale * 1e-3 * (1 + i)
        row[f"{o} peak [m]"] = scale * 0.02
    row.update({"body acc RMS": scale * 0.5, "body acc Wk RMS": scale * 0.4,
                "seat acc RMS": scale * 0.8, "seat acc Wk RMS": scale * 0.7,
                **{f"travel {i} peak [m]": scale * 0.01 * i for i in range(1, 5)},
                **{f"tyre {i} peak ratio": 1.2 if i == 3 else 0.7 for i in range(1, 5)}})
    return row


def test_the_training_road_tables_reduce_against_passive():
    lqr = {**_row(0.25), **{f"F{i} peak [N]": 100.0 * i for i in range(1, 6)},
           **{f"F{i} peak / A_p P_s": 100.0 * i / 3464.7 for i in range(1, 6)},
           "valve saturated": 0.004777, "sqrt floor": 0.0, "relief open": 0.0}
    summaries = {"lqr_training_road": {**_META, "results": {"cases": {"square": {
        "passive": _row(1.0), "LQR": lqr}}}}}
    text = find_block("lqr_training_road").render(summaries)
    assert "| z_s1 | 1.000e-03 | 2.500e-04 | 75.0 % | 0.0200 | 0.0050 | 75.0 % |" in text
    assert "| sum of the five | 1.500e-02 | 3.750e-03 | 75.0 % | | | |" in text
    assert "| body acceleration RMS [m/s^2] | 0.500 | 0.125 | -75.0 % |" in text
    assert "| peak suspension deflection 1-4 [m] | 0.0400 | 0.0100 | -75.0 % |" in text
    assert "| peak dynamic tyre load / static | 1.200 | 1.200 | 0.0 % |" in text
    assert "| largest actuator force [N] | - | 500 | 14 % of `A_p P_s` |" in text
    assert "| - | 0.5 % / 0.0 % / 0.0 % | |" in text
