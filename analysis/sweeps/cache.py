"""The sweep cache: one JSON file per (sweep, contender), keyed by a hash.

The key is a SHA-256 of the sweep's full specification, the contender's
provenance (without labels), the package versions, a hash of the source that
shapes the numbers (:func:`code_fingerprint`) and :data:`CACHE_VERSION`
(``docs/sweeps.md``, "Cache"). Floats are written with ``repr`` precision and
``inf`` as the string "inf" (:func:`model.workbench.files.write_json`), and read back
bit-identical. Every file is sealed (a SHA-256 of its content,
:func:`model.workbench.outputs.seal`): a file edited by hand or damaged is a miss,
recomputed, with a warning that names it, never a different result.
"""

from __future__ import annotations

import hashlib
import json
import warnings
from pathlib import Path
from typing import Any, Mapping

from model.workbench.files import package_versions, write_json
from model.workbench.reading import parse_json, read_file_bytes
from model.workbench.outputs import seal, unseal
from model.workbench.fingerprint import source_fingerprint

from analysis.sweeps.contenders import ContenderSpec
from analysis.sweeps.rest import rest_key
from analysis.sweeps.results import SweepCosts
from analysis.sweeps.spec import SIGNALS, SweepSpec

__all__ = ["CACHE_VERSION", "CacheWarning", "code_fingerprint", "cache_key", "cache_path",
           "load_cached", "store"]

MAX_CACHE_BYTES = 2**28
"""Largest cache file read (256 MiB; a sweep's costs are a few hundred KiB)."""

CACHE_VERSION = 4
"""Bumped whenever the meaning of a cached result changes (2: sealed files; 4: runs
start at the contender's rest state)."""

_ROOT = Path(__file__).resolve().parents[2]


def code_fingerprint() -> str:
    """Hash of the source that shapes the numbers.

    Returns
    -------
    str
        16 hexadecimal digits of :func:`model.workbench.fingerprint.source_fingerprint`
        over ``model/`` with its subpackages (the ABCF closed loop
        ``model/controllers/abcf.py``, the LQR ``model/controllers/lqr.py``, the roads,
        the compiled kernels, eq. 20), ``fuzzy/``, the contenders
        (``analysis/contenders.py``) and where the runs start (``analysis/sweeps/rest.py``).
    """
    return source_fingerprint(_ROOT, ("model", "fuzzy"),
                              ("analysis/contenders.py", "analysis/sweeps/rest.py"))


def cache_key(spec: SweepSpec, contender: ContenderSpec, versions: Mapping[str, str] | None = None,
              code: str | None = None) -> str:
    """Hash of a sweep's settings, a contender's provenance, package versions and code.

    Parameters
    ----------
    spec : SweepSpec
        The sweep (:func:`analysis.sweeps.define.define_sweeps`).
    contender : ContenderSpec
        The contender (:func:`analysis.sweeps.contenders.contender_specs`).
    versions : mapping, optional
        Package versions (default
        :func:`model.workbench.files.package_versions`).
    code : str, optional
        The code's fingerprint (default :func:`code_fingerprint`).

    Returns
    -------
    str
        20 hexadecimal digits of the SHA-256 of :data:`CACHE_VERSION`, the signals,
        the sweep, the contender, the start (:func:`analysis.sweeps.rest.rest_key`), the
        versions and the code.
    """
    material = {"cache_version": CACHE_VERSION, "signals": SIGNALS, "sweep": spec.to_dict(),
                "contender": contender.key_material(), "start": rest_key(),
                "versions": dict(versions if versions is not None else package_versions()),
                "code": code if code is not None else code_fingerprint()}
    text = json.dumps(material, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def cache_path(cache_dir: Path, spec: SweepSpec, contender: ContenderSpec, key: str) -> Path:
    """``CACHE/<sweep>_<kind>_<key>.json``.

    Parameters
    ----------
    cache_dir : Path
        The cache folder.
    spec : SweepSpec
        The sweep (:func:`analysis.sweeps.define.define_sweeps`).
    contender : ContenderSpec
        The contender (:func:`analysis.sweeps.contenders.contender_specs`).
    key : str
        From :func:`cache_key`.

    Returns
    -------
    Path
        The cache file of this sweep, contender and key.
    """
    return cache_dir / f"{spec.name}_{contender.kind}_{key}.json"


class CacheWarning(UserWarning):
    """A cache file was damaged or edited and is recomputed."""


def _refuse(path: Path, why: str) -> None:
    warnings.warn(f"cache file {path} {why}; recomputing it", CacheWarning, stacklevel=3)
    return None


def load_cached(path: Path, spec: SweepSpec, key: str) -> SweepCosts | None:
    """The cached costs in ``path``, or None (a miss).

    A missing file is a silent miss. A file that cannot be read (a pipe,
    device or link loop in its place is refused at once, never waited on;
    :func:`model.workbench.reading.read_file_bytes`), is not JSON, is nested
    too deeply, does not match its content digest (edited by hand or damaged), or
    holds another key or another number of points is a miss with a
    :class:`CacheWarning` naming the file.

    Parameters
    ----------
    path : Path
        From :func:`cache_path`.
    spec : SweepSpec
        The sweep (:func:`analysis.sweeps.define.define_sweeps`).
    key : str
        From :func:`cache_key`: the file must hold this key.

    Returns
    -------
    SweepCosts or None
        The costs (``cached`` True), or None for a miss.
    """
    try:
        raw = read_file_bytes(path, "cache file", MAX_CACHE_BYTES, missing_ok=True)
    except ValueError as exc:
        why = str(exc).split(f"{path} ", 1)[-1]
        return _refuse(path, why if why.startswith("cannot be read") else f"cannot be read: it {why}")
    if raw is None:
        return None
    try:
        doc = parse_json(raw, "cache file", path)
    except ValueError as exc:
        return _refuse(path, str(exc).split(f"{path} ", 1)[-1])
    try:
        data = unseal(doc, path)
    except ValueError as exc:
        return _refuse(path, "was edited or damaged: " + str(exc).split(": ", 1)[-1])
    if data.get("key") != key:
        return _refuse(path, "holds another sweep (its key differs from its name)")
    try:
        costs = SweepCosts.from_dict(data["costs"], cached=True)
    except (KeyError, TypeError, ValueError, AttributeError):
        return _refuse(path, "has no valid costs")
    if costs.ise.shape[0] != spec.n:
        return _refuse(path, f"holds {costs.ise.shape[0]} points, not {spec.n}")
    return costs


def store(path: Path, key: str, spec: SweepSpec, contender: ContenderSpec, costs: SweepCosts,
          versions: Mapping[str, Any], code: str) -> Path:
    """Write one sealed cache file atomically (what :func:`load_cached` reads back).

    Parameters
    ----------
    path : Path
        From :func:`cache_path`.
    key : str
        From :func:`cache_key`.
    spec : SweepSpec
        The sweep (:func:`analysis.sweeps.define.define_sweeps`).
    contender : ContenderSpec
        The contender (:func:`analysis.sweeps.contenders.contender_specs`).
    costs : SweepCosts
        The costs to keep.
    versions : mapping
        Package versions, recorded in the file.
    code : str
        The code's fingerprint, recorded in the file.

    Returns
    -------
    Path
        The file written.
    """
    return write_json(path, seal({"key": key, "sweep": spec.to_dict(),
                                  "contender": contender.provenance(),
                                  "versions": dict(versions), "code": code,
                                  "costs": costs.to_dict()}))
