"""Validation of FuzzySettings."""

import dataclasses

import pytest

from fuzzy.settings import DEFAULT_TIE_TOL, FuzzySettings, all_settings


def test_defaults_and_label():
    s = FuzzySettings()
    assert (s.and_op, s.implication, s.defuzz, s.tie_tol) == ("prod", "prod", "cog", DEFAULT_TIE_TOL)
    assert s.label == "prod-prod-cog"


def test_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        FuzzySettings().and_op = "min"


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"and_op": "max"}, r"and_op must be one of 'min', 'prod', got 'max'"),
        ({"implication": "lukasiewicz"}, r"implication must be one of 'min', 'prod'"),
        ({"defuzz": "centroid"}, r"defuzz must be one of 'cog', 'mom', got 'centroid'"),
        ({"tie_tol": -1e-3}, r"tie_tol must be a number in \[0, 0.25\)"),
        ({"tie_tol": 0.3}, r"tie_tol"),
        ({"tie_tol": "small"}, r"tie_tol must be a real number, got 'small'"),
        ({"tie_tol": float("nan")}, r"tie_tol must be a number in \[0, 0.25\)"),
    ],
)
def test_invalid_values_raise_with_valid_choices(kwargs, message):
    with pytest.raises(ValueError, match=message):
        FuzzySettings(**kwargs)


def test_all_settings_enumerates_eight_distinct_combinations():
    combos = all_settings()
    assert len(combos) == 8 == len({s.label for s in combos})
