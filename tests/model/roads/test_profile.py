"""model.roads.profile: messages of the time-grid checks."""

import numpy as np
import pytest


def test_time_grid_messages_show_plain_numbers():
    from model.roads.profile import check_time_grid
    with pytest.raises(ValueError) as info:
        check_time_grid(np.array([0.0, 0.2, 0.1]))
    assert "np.float64" not in str(info.value) and "0.2" in str(info.value)
    with pytest.raises(ValueError) as info:
        check_time_grid(np.array([0.0, 0.1, 0.3, 0.4]))
    assert "np.float64" not in str(info.value)
