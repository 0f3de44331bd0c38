"""The blocks of results.md's Pareto fronts over seeds, on the mixed road set and with travel
as a third objective, rendered from synthetic summaries; their summarisers on synthetic
``pareto.json`` files; and the commands of their experiments."""

from __future__ import annotations

import json

import pytest

from analysis.published.blocks import find_block
from analysis.published.experiments import (LONG_FRONT_BUDGET, MIXED_FRONT_BUDGET, MIXED_ROADS,
                                            SEEDS, THREE_OBJECTIVES, expand, find_experiment)
from analysis.published.pareto_blocks import composite_point, seeds_text, term_range
from analysis.published.summaries import summarise

_META = {"commands": ["python -m x"], "commit": "c", "date": "d", "quick": False}
_NAMES = ("ise", "seat_wk", "body_wk", "travel", "tyre", "force")


def _terms(ise=0.1, seat_wk=0.2, travel=1.2, **others):
    return {"ise": ise, "seat_wk": seat_wk, "body_wk": 1.0, "travel": travel, "tyre": 1.0,
            "force": 0.05, **others}


def _front(ise, seat_wk, points=10, travel=(1.3, 1.7), bad=0, sims=1220,
           objectives=("ise", "seat_wk"), roads=("square",)):
    return {"objectives": list(objectives), "points": points,
            "terms": {"ise": list(ise), "seat_wk": list(seat_wk), "body_wk": [0.9, 1.0],
                      "travel": list(travel), "tyre": [0.99, 1.05], "force": [0.044, 0.051]},
            "counts": {"candidates": sims, "simulations": sims, "rejected": bad,
                       "unstable": bad}, "roads": list(roads)}


def test_the_small_formats():
    assert seeds_text(["0", "1", "2", "3", "4"]) == "0-4"
    assert seeds_text([0, 2, 7]) == "0, 2, 7"
    assert seeds_text(["3"]) == "3"
    assert term_range(0.0312, 0.378, "ise") == "0.031 .. 0.38"
    assert term_range(1.314, 1.7, "travel", " to ") == "1.31 to 1.70"


def _seeds(every=True, reverse=0):
    abcf = {str(s): _front((0.031 + s * 0.001, 0.34 + s * 0.03), (0.109, 0.174), 60 + s)
            for s in range(5)}
    lqr = {str(s): _front((0.0044, 0.0087 + s * 0.004), (0.0015 + s * 0.0003, 0.09), 50,
                          bad=60 + s) for s in range(5)}
    total = sum(f["points"] for f in abcf.values())
    dominated = {"abcf_points": total, "abcf_by_every_lqr": total if every else total - 7,
                 "lqr_points": 250, "lqr_by_any_abcf": reverse, "abcf_by_lqr": {}}
    return {"pareto_seeds": {**_META, "results": {"seeds": {"abcf": abcf, "lqr": lqr},
                                                  "dominated": dominated},
                             "machine": {"wall_time_s": {"abcf": {"0": 34.4, "1": 36.6},
                                                         "lqr": {"0": 45.0}}}}}


def test_the_fronts_over_seeds_span_each_end_and_count_the_dominated_points():
    text = find_block("pareto_over_seeds").render(_seeds())
    assert ("| ABCF | 0-4 | 60 .. 64 | 0.031 .. 0.035 | 0.34 .. 0.46 | 0.109 .. 0.109 | "
            "0.174 .. 0.174 | 0 .. 0 |") in text
    assert "| LQR | 0-4 | 50 .. 50 | 0.0044 .. 0.0044 | 0.0087 .. 0.0247 |" in text
    assert "| 60 .. 64 |" in text           # rejected per seed, the unstable designs among them
    assert ("**Every point of every ABCF front (310 points, seeds 0-4) is dominated by the "
            "front of every LQR seed** (seeds 0-4); no point of any LQR front is dominated by "
            "an ABCF front.") in text
    assert "Wall time per seed (machine-dependent): ABCF 34 to 37 s, LQR 45 s." in text
    other = find_block("pareto_over_seeds").render(_seeds(every=False, reverse=3))
    assert "**303 of the 310 points of the ABCF fronts (seeds 0-4) are dominated" in other
    assert "3 of the 250 LQR points are dominated by the front of some ABCF seed" in other
    assert "Every point" not in other


def _lqr_mixed(ise=(0.06, 0.054), seat_wk=(0.03, 0.018)):
    per_seed = {str(s): {"stats": {"final_cost_terms": _terms(i, w)}}
                for s, (i, w) in enumerate(zip(ise, seat_wk))}
    return {**_META, "results": {"per_seed": per_seed}}


def _mixed(points_lqr=((0.036, 0.191), (0.059, 0.095)), long_dominates=(2, 0)):
    roads = ("square", "iso_c", "bump")
    long_points = [[0.031, 0.05], [0.048, 0.009]]
    results = {
        "fronts": {"abcf": _front((0.084, 0.112), (0.223, 0.257), 40, sims=3660, roads=roads),
                   "lqr": _front((0.036, 0.059), (0.095, 0.191), 2, bad=100, sims=3660,
                                 roads=roads)},
        "paper": _terms(0.544, 1.084, 0.961), "dominated": {"abcf_by_lqr": 40,
                                                            "lqr_by_abcf": 0},
        "budgets": {"abcf": 3660, "lqr": 3660, "lqr_long": 10980},
        "long": _front((0.031, 0.048), (0.009, 0.05), 2, bad=300, sims=10980, roads=roads),
        "long_dominates": {"lqr": long_dominates[0], "long_by_lqr": long_dominates[1]},
        "lqr_points": {"lqr": [list(p) for p in points_lqr], "lqr_long": long_points}}
    return {"pareto_mixed": {**_META, "results": results,
                             "machine": {"wall_time_s": {"abcf": 45.2, "lqr": 55.0,
                                                         "lqr_long": 218.4}}},
            "lqr_mixed_seeds": _lqr_mixed()}


def test_the_composite_point_is_the_mean_of_the_seeds_final_terms():
    assert composite_point(_lqr_mixed()["results"], ("ise", "seat_wk")) == pytest.approx(
        [0.057, 0.024])
    no_terms = {"per_seed": {"0": {"stats": {}}}}
    assert composite_point(no_terms, ("ise", "seat_wk")) is None


def test_the_mixed_set_block_places_the_tuned_lqr_and_the_larger_budget():
    text = find_block("pareto_mixed_set").render(_mixed())
    rows = text.splitlines()
    assert rows[2].startswith("| ABCF | 40 | 3660 | 0.084 .. 0.11 | 0.22 .. 0.26 |")
    assert rows[3].startswith("| LQR | 2 | 3660 | 0.036 .. 0.059 |") and rows[3].endswith(
        "| 100 |")                      # rejected, the unstable designs among them
    assert rows[4].startswith("| LQR, 3 x the budget | 2 | 10980 | 0.031 .. 0.048 |")
    assert rows[5].startswith("| paper's Table 3 | - | - | 0.54 | 1.1 | 0.96 |")
    assert ("On the set (square, iso_c, bump; each term averaged over the roads), at the same "
            "budget, the LQR front dominates 40 of the 40 ABCF points; the ABCF front "
            "dominates 0 of the 2 LQR points.") in text
    assert "ISE 0.544 and seat Wk 1.08 of passive on this set: worse than passive" in text
    assert ("**At this budget the LQR front is not converged**: the LQR tuned by ABC by the "
            "composite cost on the same set (`lqr_mixed_seeds`, mean of its 2 seeds' final "
            "terms: ISE 0.057, seat Wk 0.024): no point of the LQR front at 3660 simulations "
            "dominates it, and it dominates 1 of that front's 2 points.") in text
    assert ("With 3 times the budget (`--budget 10980`) the LQR front reaches ISE 0.031 to "
            "0.048 and seat Wk 0.009 to 0.05; it dominates 2 of the 2 points of the front at "
            "3660 simulations, which dominates 0 of its 2.") in text
    assert ("Wall time per front (machine-dependent): ABCF 45 s, LQR 55 s, LQR at the larger "
            "budget 218 s.") in text


def test_a_front_that_dominates_the_tuned_lqr_is_not_called_unconverged():
    text = find_block("pareto_mixed_set").render(_mixed(points_lqr=((0.03, 0.02),)))
    assert "not converged" not in text
    assert "1 of the LQR front's 1 points dominate it" in text


def _three(free=45, inside=(12, 30)):
    objectives = THREE_OBJECTIVES.split(",")
    fronts = {"abcf": _front((0.035, 0.6), (0.1, 0.9), 221, (0.68, 1.72),
                             objectives=objectives),
              "lqr": _front((0.0044, 0.7), (0.0015, 1.2), 248, (0.61, 1.81), bad=90,
                            objectives=objectives)}
    ranges = {"ise": [0.035, 0.23], "seat_wk": [0.24, 0.52], "travel": [0.91, 1.23]}
    best = {"abcf": {"ise": 0.14, "seat_wk": 0.23, "travel": 0.68},
            "lqr": {"ise": 0.096, "seat_wk": 0.2, "travel": 0.61}}
    results = {"fronts": fronts, "paper": _terms(0.33, 0.8, 1.045),
               "dominated": {"abcf_by_lqr": 221 - free, "lqr_by_abcf": 0},
               "undominated_abcf": {"points": free,
                                    "ranges": ranges if free else dict.fromkeys(ranges)},
               "within_passive_travel": {c: {"points": n, "best": best[c] if n else
                                             dict.fromkeys(objectives)}
                                         for c, n in zip(("abcf", "lqr"), inside)},
               "dominate_paper": {"abcf": 30, "lqr": 12}}
    return {"pareto3": {**_META, "results": results,
                        "machine": {"wall_time_s": {"abcf": 31.0, "lqr": 39.0}}}}


def test_the_three_objective_block():
    text = find_block("pareto_three_objectives").render(_three())
    assert "| ABCF, square road | 221 | 0.035 .. 0.6 | 0.1 .. 0.9 | 0.68 .. 1.72 |" in text
    assert ("Objectives `ise`, `seat_wk`, `travel`: both fronts reach below passive travel "
            "(travel 0.68 to 1.72 of passive for ABCF, 0.61 to 1.81 for the LQR).") in text
    assert ("45 of the 221 ABCF points are dominated by no LQR point (they span ISE 0.035 to "
            "0.23, seat Wk 0.24 to 0.52, travel 0.91 to 1.23 of passive); the ABCF front "
            "dominates 0 of the 248 LQR points.") in text
    assert ("Within the passive vehicle's travel (travel <= 1: 12 ABCF and 30 LQR points): the "
            "best ISE 0.14 for ABCF and 0.096 for the LQR, the best seat Wk 0.23 for ABCF and "
            "0.2 for the LQR.") in text
    assert ("The paper's Table 3 point: 30 ABCF and 12 LQR points dominate it in all 3 "
            "objectives; **both fronts dominate it**.") in text
    assert "Wall time per front (machine-dependent): ABCF 31 s, LQR 39 s." in text


def test_the_three_objective_block_without_undominated_or_inside_points():
    summaries = _three(free=0, inside=(0, 30))
    summaries["pareto3"]["results"]["fronts"]["abcf"]["terms"]["travel"] = [1.1, 1.7]
    summaries["pareto3"]["results"]["dominate_paper"]["lqr"] = 0
    text = find_block("pareto_three_objectives").render(summaries)
    assert "only the LQR front reaches below passive travel" in text
    assert "0 of the 221 ABCF points are dominated by no LQR point; the ABCF" in text
    assert "no ABCF point; the LQR's best ISE 0.096, seat Wk 0.2." in text
    assert "only the ABCF front dominates it." in text


def _write_front(folder, controller, points, objectives=("ise", "seat_wk"), budget=1220,
                 roads=("square",), paper=None):
    folder.mkdir(parents=True)
    front = [{"objectives": {o: p[o] for o in objectives}, "terms": p} for p in points]
    doc = {"format": "abcf-suspension/pareto", "schema_version": 1, "controller": controller,
           "objectives": list(objectives), "terms": list(_NAMES), "seed": 0, "budget": budget,
           "settings": {"pareto": {"training": {"roads": list(roads)}}},
           "counts": {"candidates": budget, "simulations": budget, "rejected": 1, "unstable": 1},
           "paper": {"terms": paper or _terms(0.33, 0.8, 1.04)}, "front": front,
           "wall_time_s": 12.5}
    (folder / "pareto.json").write_text(json.dumps(doc))


def test_the_seed_summary_counts_points_dominated_by_every_lqr_seed(tmp_path):
    _write_front(tmp_path / "abcf" / "seed_0", "abcf", [_terms(0.03, 0.2), _terms(0.2, 0.11)])
    _write_front(tmp_path / "abcf" / "seed_1", "abcf", [_terms(0.01, 0.5)])
    _write_front(tmp_path / "lqr" / "seed_0", "lqr", [_terms(0.012, 0.1)])
    _write_front(tmp_path / "lqr" / "seed_1", "lqr", [_terms(0.02, 0.002), _terms(0.009, 0.4)])
    got = summarise("pareto_seed_fronts", tmp_path, False)
    results = got["results"]
    assert sorted(results["seeds"]["abcf"]) == ["0", "1"]
    assert results["seeds"]["abcf"]["0"]["terms"]["ise"] == [0.03, 0.2]
    d = results["dominated"]
    # seed 1's (0.01, 0.5) is dominated by LQR seed 1 (0.009, 0.4) but not by seed 0
    assert (d["abcf_points"], d["abcf_by_every_lqr"]) == (3, 2)
    assert (d["lqr_points"], d["lqr_by_any_abcf"]) == (3, 0)
    assert d["abcf_by_lqr"] == {"0": {"0": 2, "1": 2}, "1": {"0": 0, "1": 1}}
    assert got["machine"]["wall_time_s"]["lqr"] == {"0": 12.5, "1": 12.5}


def test_the_mixed_summary_compares_the_two_lqr_budgets(tmp_path):
    roads = ("square", "iso_c", "bump")
    _write_front(tmp_path / "abcf", "abcf", [_terms(0.09, 0.23)], budget=3660, roads=roads)
    _write_front(tmp_path / "lqr", "lqr", [_terms(0.04, 0.19), _terms(0.02, 0.3)], budget=3660,
                 roads=roads)
    _write_front(tmp_path / "lqr_long", "lqr", [_terms(0.03, 0.05), _terms(0.07, 0.09)],
                 budget=10980, roads=roads)
    results = summarise("pareto_mixed_fronts", tmp_path, False)["results"]
    assert results["budgets"] == {"abcf": 3660, "lqr": 3660, "lqr_long": 10980}
    assert results["dominated"] == {"abcf_by_lqr": 1, "lqr_by_abcf": 0}
    assert results["long_dominates"] == {"lqr": 1, "long_by_lqr": 0}
    assert results["long"]["terms"]["ise"] == [0.03, 0.07]
    assert results["lqr_points"]["lqr"] == [[0.04, 0.19], [0.02, 0.3]]
    assert results["fronts"]["abcf"]["roads"] == list(roads)


def test_the_three_objective_summary(tmp_path):
    objectives = tuple(THREE_OBJECTIVES.split(","))
    paper = _terms(0.33, 0.8, 1.04)
    _write_front(tmp_path / "abcf", "abcf",
                 [_terms(0.14, 0.3, 0.95), _terms(0.05, 0.2, 1.3), _terms(0.25, 0.9, 0.55)],
                 objectives, paper=paper)
    _write_front(tmp_path / "lqr", "lqr", [_terms(0.01, 0.1, 1.2), _terms(0.3, 0.5, 0.6)],
                 objectives, paper=paper)
    results = summarise("pareto_three_fronts", tmp_path, False)["results"]
    # (0.05, 0.2, 1.3) is dominated by (0.01, 0.1, 1.2); the two others are not
    assert results["dominated"] == {"abcf_by_lqr": 1, "lqr_by_abcf": 0}
    assert results["undominated_abcf"] == {"points": 2, "ranges": {
        "ise": [0.14, 0.25], "seat_wk": [0.3, 0.9], "travel": [0.55, 0.95]}}
    assert results["within_passive_travel"] == {
        "abcf": {"points": 2, "best": {"ise": 0.14, "seat_wk": 0.3, "travel": 0.55}},
        "lqr": {"points": 1, "best": {"ise": 0.3, "seat_wk": 0.5, "travel": 0.6}}}
    assert results["dominate_paper"] == {"abcf": 1, "lqr": 1}


def test_the_commands_of_the_pareto_experiments():
    seeds = expand(find_experiment("pareto_seeds"), "OUT", {}, quick=False)
    assert seeds == [["tuning.pareto", "--controller", c, "--seeds", SEEDS, "--quiet", "--out",
                      f"OUT/{c}"] for c in ("abcf", "lqr")]
    assert SEEDS.startswith("0")                   # seed 0 of pareto_square is among them
    quick = expand(find_experiment("pareto_seeds"), "OUT", {}, quick=True)[0]
    assert quick[quick.index("--seeds") + 1] == "0" and "--budget" in quick

    mixed = expand(find_experiment("pareto_mixed"), "OUT", {}, quick=False)
    assert [c[c.index("--controller") + 1] for c in mixed] == ["abcf", "lqr", "lqr"]
    assert all(c[c.index("--roads") + 1] == MIXED_ROADS for c in mixed)
    assert [c[c.index("--budget") + 1] for c in mixed] == [str(MIXED_FRONT_BUDGET)] * 2 + [
        str(LONG_FRONT_BUDGET)]
    assert LONG_FRONT_BUDGET == 3 * MIXED_FRONT_BUDGET == 10980
    assert [c[-1] for c in mixed] == ["OUT/abcf", "OUT/lqr", "OUT/lqr_long"]
    for command in expand(find_experiment("pareto_mixed"), "OUT", {}, quick=True):
        budget = int(command[len(command) - 1 - command[::-1].index("--budget") + 1])
        assert budget < MIXED_FRONT_BUDGET and budget % 3 == 0   # the last --budget wins

    three = find_experiment("pareto3")
    full = expand(three, "OUT", {}, quick=False)
    assert all(c[c.index("--objectives") + 1] == THREE_OBJECTIVES for c in full[:2])
    assert full[2] == ["tuning.pareto", "plot", "OUT/abcf", "OUT/lqr", "--objectives",
                       "ise,travel", "--log", "--out", "OUT/pareto3_ise_travel.png"]
    assert three.figures == (("pareto3_ise_travel.png", "docs/figures/pareto3_ise_travel.png"),)
    square = expand(find_experiment("pareto_square"), "OUT", {}, quick=False)
    assert square[2] == ["tuning.pareto", "plot", "OUT/abcf", "OUT/lqr", "--log", "--out",
                         "OUT/pareto_square.png"]
