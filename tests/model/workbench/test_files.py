"""model.workbench.files: jsonable and json_bytes against the plain reference conversion and json.dumps."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from model.workbench.files import json_bytes, jsonable


def reference_jsonable(obj):
    """The conversion element by element (the definition jsonable's fast paths must equal)."""
    if isinstance(obj, dict):
        return {str(k): reference_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [reference_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return reference_jsonable(obj.tolist())
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        if math.isfinite(v):
            return v
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(obj, Path):
        return str(obj)
    return obj


def _random_value(rng, depth=0):
    kind = rng.integers(0, 14 if depth < 4 else 8)
    if kind == 0:
        return float(rng.choice([0.0, -0.0, 1e308, -5e-324, math.inf, -math.inf, math.nan,
                                 rng.normal() * 10.0 ** rng.integers(-300, 300)]))
    if kind == 1:
        return int(rng.integers(-2**62, 2**62)) * int(rng.integers(1, 2**40))
    if kind == 2:
        return str(rng.choice(["", "a", "é ü", "\u2603 snow", 'q"uote\\', "tab\tnl\n", "\x00"]))
    if kind == 3:
        return bool(rng.integers(0, 2))
    if kind == 4:
        return None
    if kind == 5:
        return np.float64(rng.normal())
    if kind == 6:
        return np.int32(rng.integers(-1000, 1000))
    if kind == 7:
        return Path("/tmp") / "x"
    n = int(rng.integers(0, 6))
    if kind == 8:
        return [_random_value(rng, depth + 1) for _ in range(n)]
    if kind == 9:
        return tuple(_random_value(rng, depth + 1) for _ in range(n))
    if kind == 10:
        return {str(rng.integers(0, 99)) + "k": _random_value(rng, depth + 1) for _ in range(n)}
    if kind == 11:
        return [float(x) for x in rng.normal(size=n)] + [int(x) for x in rng.integers(0, 9, n)]
    shape = tuple(int(s) for s in rng.integers(0, 4, size=int(rng.integers(0, 3))))
    a = np.asarray(rng.normal(size=shape))
    ints, bools = (a * 100).astype(np.int64), np.asarray(a > 0)
    if kind == 12 and a.size:
        a.flat[int(rng.integers(0, a.size))] = rng.choice([np.inf, -np.inf, np.nan])
    return [a, a.astype(np.float32), ints, bools][int(rng.integers(0, 4))]


@pytest.mark.parametrize("seed", range(40))
def test_jsonable_equals_the_reference_and_json_bytes_equals_json_dumps(seed):
    rng = np.random.default_rng(seed)
    data = {"a": _random_value(rng), "b": [_random_value(rng) for _ in range(8)],
            "c": {"d": _random_value(rng), "e": _random_value(rng)}}
    ref = reference_jsonable(data)
    got = jsonable(data)
    # equal as text (repr keeps -0.0 apart from 0.0 and each float's every bit)
    assert repr(got) == repr(ref)
    expected = (json.dumps(ref, indent=2, allow_nan=False) + "\n").encode()
    assert json_bytes(data) == expected


def test_json_bytes_edge_cases_equal_json_dumps():
    for data in ({}, [], [[]], [{}], {"x": []}, 0, -0.0, "s", None, True, [True, 1, 1.0],
                 [1, 2.5, -0.0, 10**30], {"ü": {"é": [1e-320, 5e-324]}}, (1, (2, (3,)))):
        assert json_bytes(data) == (json.dumps(data, indent=2, allow_nan=False) + "\n").encode()


def test_json_bytes_still_refuses_what_json_refuses():
    class Odd:
        pass
    with pytest.raises(TypeError):
        json_bytes({"x": Odd()})
    assert json_bytes({1: 2.0}) == b'{\n  "1": 2.0\n}\n'   # keys made strings by jsonable
