"""The verification files: run the checks of a subject and write or read their JSON.

``<subject>_checks.json`` holds ``schema`` (:data:`SCHEMA_VERSION`), ``subject``,
``results`` (the numbers docs/roads.md and docs/comfort.md quote, fractions as fractions)
and ``machine`` (wall times, which depend on the machine). :func:`write_checks` is its one
writer and :func:`read_checks` its one reader.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Mapping

from model.workbench.files import write_json
from model.workbench.reading import read_json_file
from model.workbench.validation import require_choice

__all__ = ["SCHEMA_VERSION", "SUBJECTS", "checks_file", "run_checks", "write_checks",
           "read_checks"]

SCHEMA_VERSION = 1
"""Version of the ``<subject>_checks.json`` layout."""


def _roads() -> dict[str, Any]:
    from model.verification.roads import road_checks

    return road_checks()


def _comfort() -> dict[str, Any]:
    from model.verification.comfort import comfort_checks

    return comfort_checks()


SUBJECTS: Mapping[str, Callable[[], dict[str, Any]]] = {"roads": _roads, "comfort": _comfort}
"""The checks of each subject: the ISO 8608 and square roads (docs/roads.md), the ISO 2631-1
weightings (docs/comfort.md)."""


def checks_file(subject: str) -> str:
    """The file name of a subject's checks.

    Parameters
    ----------
    subject : str
        A key of :data:`SUBJECTS`.

    Returns
    -------
    str
        ``<subject>_checks.json``.
    """
    return f"{require_choice('subject', subject, tuple(SUBJECTS))}_checks.json"


def run_checks(subject: str) -> dict[str, Any]:
    """Run the checks of a subject.

    Parameters
    ----------
    subject : str
        A key of :data:`SUBJECTS`.

    Returns
    -------
    dict
        ``schema``, ``subject``, ``results`` and ``machine``.
    """
    subject = require_choice("subject", subject, tuple(SUBJECTS))
    got = SUBJECTS[subject]()
    return {"schema": SCHEMA_VERSION, "subject": subject, "results": got["results"],
            "machine": got.get("machine", {})}


def write_checks(subject: str, folder: Path | str) -> Path:
    """Run the checks of a subject and write them to ``folder/<subject>_checks.json``.

    Parameters
    ----------
    subject : str
        A key of :data:`SUBJECTS`.
    folder : Path or str
        The output folder (created if missing).

    Returns
    -------
    Path
        The file written (atomically).
    """
    return write_json(Path(folder) / checks_file(subject), run_checks(subject))


def read_checks(path: Path | str, subject: str) -> dict[str, Any]:
    """Read a checks file written by :func:`write_checks`.

    Parameters
    ----------
    path : Path or str
        The file, or the folder holding ``<subject>_checks.json``.
    subject : str
        The subject expected.

    Returns
    -------
    dict
        Its content.

    Raises
    ------
    ValueError
        For a file of another subject or schema version.
    """
    path = Path(path)
    if path.is_dir():
        path = path / checks_file(subject)
    data = read_json_file(path, "checks file", 2**28)
    if not isinstance(data, dict) or data.get("schema") != SCHEMA_VERSION \
            or data.get("subject") != subject:
        raise ValueError(f"{path} is not a {subject} checks file of schema {SCHEMA_VERSION} "
                         f"(python -m model.verification {subject})")
    return data
