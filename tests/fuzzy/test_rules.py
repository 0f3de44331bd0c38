"""Table 1 as data, checked against the table as printed in the paper."""

import numpy as np
import pytest

from fuzzy.rules import (N_SETS, RULE_TABLE, SET_NAMES, antisymmetry_defects, format_table,
                         is_antisymmetric, rule_table)

# Table 1 exactly as it appears in the paper's text (tab-separated, "Z" for
# zero; the header row is the error rate, the first column the error).
PRINTED_TABLE_1 = """\
u_m\t\\dot{e}\t\t\t\t\t\t
\tNB\tNM\tNS\tZ\tPS\tPM\tPB
NB\tNM\tNS\tNS\tNS\tZ\tPS\tPM
NM\tNM\tNM\tNM\tNS\tPS\tPM\tPM
NS\tNB\tNM\tNM\tNS\tPM\tPB\tPB
Z\tNB\tNB\tNM\tZ\tPM\tPB\tPB
PS\tNB\tNB\tNM\tPS\tPM\tPM\tPB
PM\tNM\tNM\tNS\tPS\tPM\tPM\tPM
PB\tNM\tNS\tZ\tPS\tPS\tPS\tPM
"""


def _index(label: str) -> int:
    return SET_NAMES.index("ZE" if label == "Z" else label)


def _parse_printed():
    lines = PRINTED_TABLE_1.splitlines()
    assert lines[0].split("\t")[1] == "\\dot{e}"  # columns are the error rate
    header = [_index(x) for x in lines[1].split("\t")[1:]]
    rows = {}
    for line in lines[2:]:
        label, *cells = line.split("\t")
        rows[_index(label)] = {header[j]: _index(x) for j, x in enumerate(cells)}
    return rows


def test_table_matches_paper_cell_by_cell():
    printed = _parse_printed()
    assert sorted(printed) == list(range(N_SETS))
    for i in range(N_SETS):
        for j in range(N_SETS):
            assert RULE_TABLE[i][j] == printed[i][j], (
                f"e={SET_NAMES[i]}, de={SET_NAMES[j]}: table has "
                f"{SET_NAMES[RULE_TABLE[i][j]]}, paper {SET_NAMES[printed[i][j]]}"
            )


def test_table_is_immutable_and_copies_are_fresh():
    assert isinstance(RULE_TABLE, tuple) and all(isinstance(r, tuple) for r in RULE_TABLE)
    a = rule_table()
    a[0, 0] = 99
    assert rule_table()[0, 0] == RULE_TABLE[0][0]
    assert rule_table().shape == (7, 7)
    assert set(np.unique(rule_table())) <= set(range(N_SETS))


def test_table_is_exactly_antisymmetric():
    # Finding: contrary to first impressions, every cell satisfies
    # T[6-i][6-j] == 6 - T[i][j]; no cell breaks point symmetry.
    assert antisymmetry_defects() == []
    assert is_antisymmetric()


def test_table_has_no_other_symmetry():
    t = rule_table()
    assert not np.array_equal(t, t.T)  # not symmetric under transposition
    assert not np.array_equal(t[::-1, :], 6 - t)  # not odd in e alone
    assert not np.array_equal(t[:, ::-1], 6 - t)  # not odd in de alone
    # Monotone along de in every row, but not along e (ends turn back).
    assert np.all(np.diff(t, axis=1) >= 0)
    assert np.any(np.diff(t, axis=0) < 0)


def test_defect_finder_reports_mirror_pairs():
    t = rule_table()
    t[0, 1] = 4  # break one cell; its mirror (6, 5) becomes a defect too
    assert antisymmetry_defects(t) == [(0, 1), (6, 5)]
    assert not is_antisymmetric(t)
    with pytest.raises(ValueError, match="square"):
        antisymmetry_defects(np.zeros((2, 3), dtype=int))


def test_format_table_round_trips_names():
    text = format_table()
    assert text.splitlines()[1].split("\t") == ["NB", "NM", "NS", "NS", "NS", "ZE", "PS", "PM"]
