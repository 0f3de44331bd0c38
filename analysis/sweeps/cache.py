"""The sweep cache: one JSON file per (sweep, contender), keyed by a hash.

The key is a SHA-256 of the sweep's full specification, the contender's
provenance (without labels), the package versions, a hash of the source that
shapes the numbers (:func:`code_fingerprint`) and :data:`CACHE_VERSION`
(``docs/sweeps.md``, "Cache"). Floats are written with ``repr`` precision and
``inf`` as the string "inf" (:func:`model.files.write_json`), and read back
bit-identical.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any, Mapping

from model.files import package_versions, write_json

from .contenders import ContenderSpec
from .results import SweepCosts
from .spec import SIGNALS, SweepSpec

__all__ = ["CACHE_VERSION", "code_fingerprint", "cache_key", "cache_path", "load_cached",
           "store"]

CACHE_VERSION = 1
"""Bumped whenever the meaning of a cached result changes."""

_ROOT = Path(__file__).resolve().parents[2]


def code_fingerprint() -> str:
    """Hash of the source that shapes the numbers: ``model/``, ``fuzzy/`` (with
    the ABCF closed loop, ``fuzzy/abcf.py``) and the contenders
    (``analysis/contenders.py``, ``lqr.py``, ``linearize.py``)."""
    files = (sorted((_ROOT / "model").glob("*.py")) + sorted((_ROOT / "fuzzy").glob("*.py"))
             + [_ROOT / "analysis" / f for f in ("contenders.py", "lqr.py", "linearize.py")])
    h = hashlib.sha256()
    for f in files:
        if f.exists():
            h.update(f.relative_to(_ROOT).as_posix().encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def cache_key(spec: SweepSpec, contender: ContenderSpec, versions: Mapping[str, str] | None = None,
              code: str | None = None) -> str:
    """Hash of a sweep's settings, a contender's provenance, package versions and code."""
    material = {"cache_version": CACHE_VERSION, "signals": SIGNALS, "sweep": spec.to_dict(),
                "contender": contender.key_material(),
                "versions": dict(versions if versions is not None else package_versions()),
                "code": code if code is not None else code_fingerprint()}
    text = json.dumps(material, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def cache_path(cache_dir: Path, spec: SweepSpec, contender: ContenderSpec, key: str) -> Path:
    """``CACHE/<sweep>_<kind>_<key>.json``."""
    return cache_dir / f"{spec.name}_{contender.kind}_{key}.json"


def load_cached(path: Path, spec: SweepSpec, key: str) -> SweepCosts | None:
    """The cached costs in ``path``, or None when missing, unreadable, of
    another key or of another number of points."""
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if data.get("key") != key:
        return None
    try:
        costs = SweepCosts.from_dict(data["costs"], cached=True)
    except (KeyError, TypeError, ValueError):
        return None
    return costs if costs.ise.shape[0] == spec.n else None


def store(path: Path, key: str, spec: SweepSpec, contender: ContenderSpec, costs: SweepCosts,
          versions: Mapping[str, Any], code: str) -> Path:
    """Write one cache file atomically (what :func:`load_cached` reads back)."""
    return write_json(path, {"key": key, "sweep": spec.to_dict(),
                             "contender": contender.provenance(), "versions": dict(versions),
                             "code": code, "costs": costs.to_dict()})
