"""The pages equal what the committed summaries render (no simulation)."""

from __future__ import annotations

import json

import pytest

from analysis.published.experiments import EXPERIMENTS, ROOT
from analysis.published.pages import (DATA_FOLDER, PAGES, blocks_of, read_summaries,
                                      render_page, stale_pages)
from analysis.published.blocks import BLOCKS


def test_every_page_equals_its_rendering_from_the_committed_summaries():
    assert stale_pages() == [], ("regenerate with python -m analysis.published "
                                 "(or --render after editing a page's prose)")


def test_every_experiment_has_a_committed_full_summary():
    summaries = read_summaries(ROOT / DATA_FOLDER)
    assert sorted(summaries) == sorted(e.name for e in EXPERIMENTS)
    for name, summary in summaries.items():
        assert summary["experiment"] == name
        assert summary["quick"] is False, name
        assert summary["commands"] and all(c.startswith("python -m ") for c in summary["commands"])


def test_every_block_is_quoted_by_a_page_and_every_quoted_block_exists():
    quoted = [name for page in PAGES for name in blocks_of((ROOT / page).read_text())]
    assert sorted(set(quoted)) == sorted(b.name for b in BLOCKS)


def _summary(name, results, quick=False):
    return {"experiment": name, "commands": [f"python -m tuning.abc --out reports/{name}"],
            "commit": "abc1234", "date": "2026-01-01", "quick": quick, "results": results}


def _stats(mean, std=0.0):
    return {"mean": mean, "std": std, "min": mean - std, "max": mean + std}


def test_a_block_is_replaced_by_its_rendering_and_the_prose_around_it_is_kept():
    outputs = {o: {"ise_reduction": _stats(0.9731, 0.0004), "peak_reduction": _stats(0.5)}
               for o in ("z_s1", "z_s2", "z_s3", "z_s4", "z_us5", "z_c", "pitch", "roll")}
    summaries = {"main_seeds": _summary("main_seeds", {"outputs": outputs})}
    page = ("before\n<!-- published: main_seeds_table -->\nold text 12.3\n<!-- /published -->\n"
            "after\n")
    got = render_page(page, summaries)
    assert got.startswith("before\n<!-- published: main_seeds_table -->\n| measure | z_s1 |")
    assert got.endswith("<!-- /published -->\nafter\n")
    assert "old text" not in got
    assert "| ISE reduction, mean ± std [%] | 97.3 ± 0.0 |" in got
    assert "| peak reduction, mean ± std [%] | 50.0 ± 0.0 |" in got
    assert "(commit abc1234, 2026-01-01)" in got and "`python -m tuning.abc --out" in got
    assert render_page(got, summaries) == got          # rendering is idempotent


def test_a_block_without_its_summaries_is_left_as_it_is():
    page = "<!-- published: lqr_seeds_table -->\nkept\n<!-- /published -->\n"
    assert render_page(page, {}) == page


def test_an_unknown_block_is_refused():
    with pytest.raises(ValueError, match="unknown block 'nope'"):
        render_page("<!-- published: nope -->\n<!-- /published -->\n", {})


def test_a_quick_summary_says_so_in_the_provenance_line():
    outputs = {"z_s1": {"ise_reduction": _stats(0.9), "peak_reduction": _stats(0.5)}}
    summaries = {"main_seeds": _summary("main_seeds", {"outputs": outputs}, quick=True)}
    page = "<!-- published: main_seeds_table -->\n<!-- /published -->\n"
    assert "`docs/data/main_seeds.json` (--quick)" in render_page(page, summaries)


def test_the_committed_summaries_are_small():
    for path in sorted((ROOT / DATA_FOLDER).glob("*.json")):
        assert path.stat().st_size < 64_000, path.name
        json.loads(path.read_text())
