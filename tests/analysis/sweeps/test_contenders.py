"""analysis.sweeps.contenders: an ABCF result file tuned with unknown closed-loop
settings is refused, not run with the defaults."""

from __future__ import annotations

import json

import pytest

from analysis.sweeps import contender_specs


def test_abc_file_with_null_settings_is_refused_naming_the_file(tmp_path):
    path = tmp_path / "settings_null.json"
    path.write_text(json.dumps({"centres_table3_layout": [[1.0] * 5] * 7, "settings": None}))
    with pytest.raises(ValueError, match=f"{path}: 'settings' must be an object, got null"):
        contender_specs(["abcf"], path)
