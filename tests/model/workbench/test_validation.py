"""model.workbench.validation: messages of the range checks."""

import numpy as np
import pytest


def test_range_messages_show_plain_numbers():
    from model.workbench.validation import require_range
    with pytest.raises(ValueError) as info:
        require_range("bounds", (np.float64(1.0), np.float64(2.0), np.float64(3.0)))
    assert "np.float64" not in str(info.value) and "(1.0, 2.0, 3.0)" in str(info.value)
