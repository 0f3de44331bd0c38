"""The paper's Table 3 (model.controllers.abcf.TABLE3): the structure docs/tuning.md reads in it."""

from __future__ import annotations

import numpy as np

from model.controllers.abcf import TABLE3


def test_table3_is_antisymmetric_to_a_quarter_percent_of_its_largest_centre():
    centres = np.asarray(TABLE3)                      # row i = controller i + 1, c1..c7 [N]
    defect = np.abs(centres + centres[:, ::-1])       # c_j + c_(8-j), zero for an odd controller
    assert np.max(defect) <= 0.0025 * np.max(np.abs(centres))
    np.testing.assert_array_equal(centres[:, [0, 6]], 0.0)   # c1 = c7 = 0 exactly
    assert np.max(np.abs(centres[:, 3])) < 0.05              # c4 about 0 [N]
