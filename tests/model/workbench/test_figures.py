"""model.workbench.figures: the page checks find what they name, and text pages continue a
cut table under its head."""

from __future__ import annotations

import numpy as np
import pytest

from model.workbench.figures import (CONTENDER_COLOURS, CONTINUED, KEEP_TOGETHER,
                                     continued_without_head, contender_colours, new_figure,
                                     overlapping_text, page_body, page_problems, page_title,
                                     paginate, repeated_units, table_head, text_page,
                                     text_pages)


def test_overlapping_texts_are_found_and_apart_ones_are_not():
    fig = new_figure()
    fig.text(0.1, 0.5, "a label of some length")
    fig.text(0.12, 0.5, "another one")
    fig.text(0.1, 0.2, "far below")
    found = overlapping_text(fig)
    assert len(found) == 1 and "'a label of some length' overlaps 'another one'" in found[0]


def test_tick_labels_of_ticks_not_drawn_do_not_count():
    fig = new_figure((4, 3), layout="constrained")
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_xlim(0.05, 0.95)         # the locator's 0.0 and 1.0 lie outside the view
    ax.set_title("title")
    assert page_problems(fig) == []


def test_a_unit_given_twice_is_found():
    fig = new_figure()
    fig.text(0.1, 0.9, "all relief_peak_flow_m3_s [m^3/s]")
    fig.text(0.1, 0.8, "z_s1 peak [mm] and z_s2 peak [mm]")
    fig.text(0.1, 0.7, "J_eq20 [m^2]; force peak [N]; over [min, max] and [min, max]")
    found = repeated_units(fig)
    assert found == ["'all relief_peak_flow_m3_s [m^3/s]' gives [m^3/s] twice",
                     "'z_s1 peak [mm] and z_s2 peak [mm]' gives [mm] twice"]


def test_a_legend_over_points_is_found():
    fig = new_figure((4, 3), layout="constrained")
    ax = fig.subplots()
    ax.plot(np.linspace(0, 1, 50), np.full(50, 0.95), label="points along the top")
    ax.set_ylim(0, 1)
    ax.legend(loc="upper right")
    assert any("covers" in p for p in page_problems(fig))
    ax.legend(loc="lower left")
    assert page_problems(fig) == []


def test_a_long_title_pushes_the_body_down():
    fig = text_page("a title long enough to wrap onto a second line of the page " * 2,
                    "header\n------\nrow")
    assert page_problems(fig) == []
    assert page_body(fig) == ["header", "------", "row"]
    assert page_title(fig).startswith("a title long enough")


def _table(title: str, rows: int) -> str:
    return "\n".join([title, "measure    value", "----------------"]
                     + [f"row {k:3d}    {k}" for k in range(rows)])


def test_a_cut_table_continues_under_its_title_and_heads():
    text = "intro line\n\n" + _table("Table A", 150) + "\n\n" + _table("Table B", 5)
    pages = paginate(text, 60)
    assert [p[:3] for p in pages[1:3]] == [["Table A" + CONTINUED, "measure    value",
                                            "----------------"]] * 2
    assert sum(line.startswith("row") for p in pages for line in p) == 155
    assert all(len(p) <= 60 for p in pages)
    figs = [fig for _, fig in text_pages("Tables", text, 60)]
    assert continued_without_head(figs) == []
    # a page that continues a table without its head is found
    bare = [text_page(page_title(figs[0]), "\n".join(page_body(figs[0]))),
            text_page("Tables (2/4)", "\n".join(page_body(figs[1])[3:]))]
    assert continued_without_head(bare) == [
        "page 2: 'row  55    55' continues 'Table A' of page 1 without its head"]


def test_a_short_paragraph_is_never_cut():
    text = _table("Table A", 40) + "\n\n" + _table("Table B", KEEP_TOGETHER - 3)
    pages = paginate(text, 60)
    assert len(pages) == 2 and pages[1][0] == "Table B"
    assert table_head(pages[1]) == pages[1][:3]
    with pytest.raises(ValueError, match="at least 10"):
        paginate(text, 5)


def test_one_colour_per_contender_whatever_the_figure():
    one = contender_colours(["passive", "ABCF", "LQR"])
    other = contender_colours(["LQR-Bryson", "LQR s0", "ABCF s1", "ABCF (mean of 5 seeds)",
                               "ABCF (paper's Table 3)", "passive"])
    assert one == CONTENDER_COLOURS
    assert other["LQR s0"] == other["ABCF s1"].replace("red", "blue") == "tab:blue"
    assert other["ABCF (mean of 5 seeds)"] == CONTENDER_COLOURS["ABCF"]
    assert other["passive"] == CONTENDER_COLOURS["passive"]
    variants = {other["LQR-Bryson"], other["ABCF (paper's Table 3)"]}
    assert len(variants) == 2 and not variants & set(CONTENDER_COLOURS.values())
    assert contender_colours(["front A", "front B"]) == {"front A": "tab:green",
                                                         "front B": "tab:olive"}
