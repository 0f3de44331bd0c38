"""What a result path holds: one ``abc_result.json`` (:mod:`tuning.results`) or the
folder of a seeds run (:mod:`tuning.seeds.summary`)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["SEEDS_SUMMARY_NAME", "RESULT_KINDS", "result_kind", "is_seeds_folder"]


SEEDS_SUMMARY_NAME = "seeds_summary.json"
"""File name of the summary of a seeds run in its ``--out`` (:mod:`tuning.seeds.summary`)."""


RESULT_KINDS = ("result", "seeds")
"""What :func:`result_kind` tells apart: one ``abc_result.json``, or a seeds run's folder."""


def result_kind(path: str | Path) -> str:
    """Whether ``path`` is a single result file (``"result"``) or a seeds folder (``"seeds"``).

    A folder holding ``seeds_summary.json`` (the ``--out`` of
    ``python -m tuning.abc --seeds``) is ``"seeds"``; anything else is
    ``"result"``, left to :func:`tuning.results.read_result` to accept or refuse (a
    folder without a summary is refused there, saying so). A seeds folder is
    read by :func:`tuning.seeds.summary.read_seeds`.

    Parameters
    ----------
    path : str or Path
        A result file or a folder.

    Returns
    -------
    str
        ``"seeds"`` or ``"result"``.
    """
    return "seeds" if is_seeds_folder(path) else "result"


def is_seeds_folder(path: str | Path | None) -> bool:
    """Whether ``path`` is a folder holding a ``seeds_summary.json`` (a seeds run's ``--out``).

    Parameters
    ----------
    path : str or Path or None
        Any path; None and a blank string (an ``--abc`` or ``--lqr`` not given) are not.

    Returns
    -------
    bool
        True for a seeds folder.
    """
    if path is None or not str(path).strip():
        return False
    p = Path(path)
    return p.is_dir() and (p / SEEDS_SUMMARY_NAME).exists()
