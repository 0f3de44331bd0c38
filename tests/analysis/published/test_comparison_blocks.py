"""The blocks of docs/comparison.md rendered from synthetic summaries."""

from __future__ import annotations

from analysis.published.blocks import find_block
from analysis.published.comparison_blocks import largest_spread, wins

_CASES = ("square", "bump", "iso_c")


def _stats(mean, std=0.0):
    return {"mean": mean, "std": std, "min": mean - std, "max": mean + std}


def _group(j, seat, roll, peak, rms, std=0.0):
    return {"seeds": [0, 1, 2], "diverged": [],
            "reduction": {"J": _stats(j, std), "seat Wk": _stats(seat), "roll peak": _stats(roll)},
            "values": {"force peak [N]": _stats(peak), "force RMS [N]": _stats(rms)}}


def _single(j, seat, peak, rms):
    return {"reduction": {"J": j, "seat Wk": seat, "roll peak": 0.5},
            "values": {"force peak [N]": peak, "force RMS [N]": rms}}


def _summaries():
    main, literal = {}, {}
    for k, case in enumerate(_CASES):
        lqr = _group((0.9, 0.7, 0.8)[k], (0.6, 0.5, 0.2)[k], 0.5, 520.0, (200.0, 150.0, 300.0)[k],
                     std=(0.01, 0.02, 0.25)[k])
        main[case] = {"ABCF": _group((0.95, 0.6, 0.9)[k], (0.7, 0.4, 0.3)[k], 0.8, 519.5,
                                     (160.0, 180.0, 250.0)[k], std=0.004),
                      "LQR": lqr, "LQR-Bryson": _single(0.8, (0.9, 0.3, 0.1)[k], 480.0, 170.0)}
        literal[case] = {"ABCF": _group((0.95, 0.5, 0.7)[k], (-1.3, 0.1, -0.2)[k],
                                        (-2.74, 0.1, 0.2)[k], 519.0, 160.0, std=0.04),
                         "LQR": lqr, "LQR-Bryson": main[case]["LQR-Bryson"]}
    meta = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}
    return {"compare_main": {**meta, "results": {"cases": main},
                             "machine": {"experiment_wall_time_s": 21.6}},
            "compare_literal": {**meta, "results": {"cases": literal},
                                "machine": {"experiment_wall_time_s": 6.2}}}


def test_wins_and_the_largest_spread():
    s = _summaries()
    assert wins(s, "compare_main", "J") == {"ABCF": ["square", "iso_c"], "LQR": ["bump"]}
    assert wins(s, "compare_main", "force RMS [N]", part="values", larger=False) == {
        "ABCF": ["square", "iso_c"], "LQR": ["bump"]}
    assert largest_spread(s, "compare_main", "LQR") == (0.25, "J", "iso_c")


def test_the_reading_states_who_wins_where_from_the_summaries():
    text = find_block("comparison_reading").render(_summaries())
    assert ("the tuned LQR has the larger reduction on bump, the structured ABCF on square, "
            "iso_c; seat comfort (Wk): the tuned LQR on bump, the ABCF on square, iso_c.") in text
    assert "depends most on its seed on iso_c (std 25 points, 55 to 105 % over the seeds)" in text
    assert "the structured ABCF's largest std over seeds is 0.4 points (J, " in text
    assert "best seat comfort of the three on square." in text
    assert "is 520.0 N; the ABCF's mean RMS force is below the tuned LQR's on 2 of 3 cases " \
           "(square, iso_c)" in text
    assert "roll peak on the square road -274 ± 0 %" in text
    assert "seat comfort worse than passive on 2 cases of 3 (square, iso_c)" in text
    assert "the tuned LQR has the larger J reduction on 2 of 3 (bump, iso_c)" in text


def test_the_force_peak_and_the_timings():
    s = _summaries()
    assert "on any case is 520.0 N." in find_block("comparison_force_peak").render(s)
    text = find_block("comparison_timings").render(s)
    assert "(wall time, machine-dependent)" in text
    assert "(8 contenders, 24 simulations, without the PDF) took 22 s; the literal one 6 s." \
        in text
