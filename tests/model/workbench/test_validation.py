"""model.workbench.validation: messages of the range checks."""

import numpy as np
import pytest


def test_range_messages_show_plain_numbers():
    from model.workbench.validation import require_range
    with pytest.raises(ValueError) as info:
        require_range("bounds", (np.float64(1.0), np.float64(2.0), np.float64(3.0)))
    assert "np.float64" not in str(info.value) and "(1.0, 2.0, 3.0)" in str(info.value)


def test_distinct_entries_are_kept_and_one_given_twice_is_refused():
    from model.workbench.validation import require_distinct
    assert require_distinct("optimisers", ["abc", "pso"]) == ("abc", "pso")
    with pytest.raises(ValueError, match=r"^optimisers gives 'abc' twice; give each once, got "
                                         r"\('abc', 'pso', 'abc'\)$"):
        require_distinct("optimisers", ["abc", "pso", "abc"])
    with pytest.raises(ValueError, match=r"^factors gives 1\.0 twice; give each once, got \(1, 1\.0\)"):
        require_distinct("factors", [1, 1.0])  # equal numbers, whatever their type
    with pytest.raises(ValueError, match=r"^values mu gives 5\.0 N twice"):
        require_distinct("values mu", np.array([5.0, 5.0]), "N")
