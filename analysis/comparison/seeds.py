"""Tuned controllers over seeds in a comparison: the seeds groups and a contender per seed.

``python -m analysis.compare --abc SEEDS_FOLDER`` (the ``--out`` of
``python -m tuning.abc --seeds 0-4``) compares the passive vehicle, the ABCF
vehicle of every seed and the LQR on the same cases; ``--lqr SEEDS_FOLDER``
(``--controller lqr --seeds``) does the same for the tuned LQR, with the
hand-set Bryson LQR once beside the seeds (``"LQR-Bryson"``); both may be
given at once. The seeds are read through :func:`tuning.seeds.summary.read_seeds`
(each seed's result, and the summary checked against them).

A seeds group is :data:`ABCF_GROUP` or :data:`LQR_GROUP` (:class:`SeedsGroup`);
a seed contender carries ``info["seed"]`` and ``info["seeds_group"]`` (a
contender with a seed and no group is ABCF's). Their measures are summarised
over the seeds by :mod:`analysis.comparison.spread`.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from model.parameters import Parameters
from model.workbench.errors import SettingError, prefixed
from model.workbench.figures import CONTENDER_COLOURS
from tuning.result_kinds import is_seeds_folder

from analysis.contenders import Contender, abcf, tuned_lqr
from analysis.options import check_abc_file

__all__ = ["SeedsGroup", "ABCF_SEEDS", "LQR_SEEDS", "ABCF_GROUP", "LQR_GROUP", "GROUPS",
           "GROUP_COLOURS", "find_group", "seed_count", "check_seeds_or_files",
           "seeds_contenders", "lqr_seeds_contenders", "group_of", "seed_contender_names",
           "seeds_groups", "has_seeds"]

ABCF_SEEDS = "ABCF"
"""Label of the ABCF vehicle over the seeds in tables and the JSON (``abcf_over_seeds``)."""

LQR_SEEDS = "LQR"
"""Label of the tuned LQR over the seeds in tables and the JSON (``lqr_over_seeds``)."""


@dataclass(frozen=True)
class SeedsGroup:
    """The seed contenders of one tuned controller in a comparison.

    Attributes
    ----------
    label : str
        ``"ABCF"`` or ``"LQR"``: the column head and the contenders' prefix
        (``"ABCF s<N>"``).
    json_key : str
        Entry of ``comparison.json`` (``"abcf_over_seeds"``).
    option : str
        The command-line option that gives its folder (``--abc``).
    """

    label: str
    json_key: str
    option: str

    def contender_name(self, seed: int) -> str:
        """``"<label> s<seed>"``.

        Parameters
        ----------
        seed : int
            The seed.

        Returns
        -------
        str
            The name of that seed's contender.
        """
        return f"{self.label} s{int(seed)}"


ABCF_GROUP = SeedsGroup(ABCF_SEEDS, "abcf_over_seeds", "--abc")
"""The ABCF seeds (``--abc SEEDS_FOLDER``)."""

LQR_GROUP = SeedsGroup(LQR_SEEDS, "lqr_over_seeds", "--lqr")
"""The tuned LQR seeds (``--lqr SEEDS_FOLDER``)."""

GROUPS = (ABCF_GROUP, LQR_GROUP)
"""Every seeds group, in the order shown."""

GROUP_COLOURS = {ABCF_SEEDS: CONTENDER_COLOURS["ABCF"], LQR_SEEDS: CONTENDER_COLOURS["LQR"]}
"""Bar colour of each group's label in the reduction chart (matplotlib colour names): the
contender's colour in every figure (:data:`model.workbench.figures.CONTENDER_COLOURS`)."""


def find_group(group: SeedsGroup | str) -> SeedsGroup:
    """The seeds group of a label.

    Parameters
    ----------
    group : SeedsGroup or str
        A group, or its label (``"ABCF"``, ``"LQR"``).

    Returns
    -------
    SeedsGroup

    Raises
    ------
    ValueError
        An unknown label, naming the valid ones.
    """
    if isinstance(group, SeedsGroup):
        return group
    for g in GROUPS:
        if g.label == group:
            return g
    raise ValueError(f"unknown seeds group {group!r}; valid: {', '.join(g.label for g in GROUPS)}")


def seed_count(abc: str | Path | None) -> int:
    """Seeds with a result in a seeds folder's summary.

    Read without checking (for the memory estimate, before anything is
    built); :func:`seeds_contenders` checks the folder.

    Parameters
    ----------
    abc : str or Path or None
        An ``--abc`` or ``--lqr`` value.

    Returns
    -------
    int
        0 when ``abc`` is not a seeds folder; else the seeds with a result,
        at least 1 (1 when the summary cannot be read: the loader says why later).
    """
    if not is_seeds_folder(abc):
        return 0
    from model.workbench.reading import read_json_file
    from tuning.result_kinds import SEEDS_SUMMARY_NAME
    try:
        data = read_json_file(Path(abc) / SEEDS_SUMMARY_NAME, "seeds summary", 2**26)
        return max(1, len(data.get("seeds_with_result") or []))
    except (OSError, ValueError, AttributeError):
        return 1  # the loader says what is wrong


def check_seeds_or_files(abc: str | Path | None, lqr: str | Path | None) -> tuple[int, int]:
    """Check ``--abc`` and ``--lqr`` before anything is built; the contenders each gives.

    A seeds folder is counted (:func:`seed_count`; the folder itself is
    checked when it is read); anything else must pass
    :func:`analysis.options.check_abc_file`.

    Parameters
    ----------
    abc : str or Path or None
        ``--abc``: an ``abc_result.json``, a seeds folder, or None (Table 3).
    lqr : str or Path or None
        ``--lqr``: a tuned LQR's ``abc_result.json``, a seeds folder, or None.

    Returns
    -------
    (int, int)
        ABCF contenders (seeds, or 1) and tuned LQR contenders (seeds, 1
        for a file, 0 without ``--lqr``).

    Raises
    ------
    ValueError
        One line naming the option and the file.
    """
    n_abcf = seed_count(abc)
    if not n_abcf:
        check_abc_file(abc)
    n_lqr = seed_count(lqr)
    if not n_lqr:
        check_abc_file(lqr, "lqr_file")
    return max(1, n_abcf), n_lqr or int(lqr is not None)


def seeds_contenders(folder: str | Path, parameters: Parameters | None = None,
                     force_bound: float | None = None) -> list[Contender]:
    """One ABCF contender per seed of a seeds folder, named ``"ABCF s<N>"``.

    Parameters
    ----------
    folder : path
        The ``--out`` of ``python -m tuning.abc --seeds`` (checked by
        :func:`tuning.seeds.summary.read_seeds`).
    parameters : Parameters, optional
        The comparison's plant parameters: a seed tuned with others gets an
        ``info["note"]`` naming them.
    force_bound : float, optional
        Clip of the commanded forces [N] (equal authority, as
        :func:`analysis.contenders.abcf`).

    Returns
    -------
    list of Contender
        In increasing seed order; ``info`` holds ``seed``, ``seeds_folder``
        and the digest of the seed's ``abc_result.json``.

    Raises
    ------
    ValueError
        The loader's one-line messages, prefixed by ``abc FOLDER``.
    """
    from tuning.seeds.summary import read_seeds as load_seeds

    folder = Path(folder)
    try:
        seeds = load_seeds(folder)
    except ValueError as exc:
        raise prefixed(exc, f"abc {folder}: ", "abc") from None
    if seeds.controller != "abcf":
        raise SettingError(f"abc {folder}: holds tuned LQR seeds (\"controller\": "
                           f"\"{seeds.controller}\"), not ABCF centres: pass it with lqr_file",
                           "abc", "lqr_file")
    if not seeds.seeds:
        raise SettingError(f"abc {folder}: no seed of this run has tuned centres "
                           f"(seeds {list(seeds.failed_seeds)} found no finite cost)", "abc")
    now = (parameters or Parameters()).to_flat()
    out = []
    for s in seeds.seeds:
        r = seeds.results[s]
        c = abcf(r.centres, r.closed_loop, source=f"tuned centres of seed {s} from {folder}",
                 force_bound=force_bound)
        info: dict[str, Any] = {"seed": s, "seeds_group": ABCF_SEEDS,
                                "seeds_folder": str(folder), "abc_file": str(r.path),
                                "abc_sha256": hashlib.sha256(Path(r.path).read_bytes()
                                                             ).hexdigest()}
        note = _parameter_note(r.data.get("parameters"), now)
        if note:
            info["note"] = note
        out.append(replace(c, name=ABCF_GROUP.contender_name(s), info={**c.info, **info}))
    if seeds.failed_seeds:
        out[0] = replace(out[0], info={**out[0].info, "note": (
            f"seeds {list(seeds.failed_seeds)} of {folder} found no finite cost and are "
            "left out")})
    return out


def _parameter_note(tuned_with: Any, now: Mapping[str, float]) -> str | None:
    if not isinstance(tuned_with, Mapping):
        return None
    diff = [k for k in now if k in tuned_with and isinstance(tuned_with[k], (int, float))
            and not np.isclose(float(tuned_with[k]), now[k], rtol=1e-12, atol=0.0)]
    return f"tuned with other parameters: {', '.join(diff)}" if diff else None


def lqr_seeds_contenders(folder: str | Path, parameters: Parameters | None = None,
                         force_bound: float | None = None) -> list[Contender]:
    """One tuned LQR contender per seed of a ``--controller lqr --seeds`` folder, ``"LQR s<N>"``.

    Parameters
    ----------
    folder : path
        The ``--out`` of ``python -m tuning.abc --controller lqr --seeds``
        (checked by :func:`tuning.seeds.summary.read_seeds`).
    parameters : Parameters, optional
        The comparison's plant: each seed's gain is re-designed from its
        tuned weights for it (:func:`analysis.contenders.tuned_lqr`); a seed
        tuned with other parameters gets an ``info["note"]``.
    force_bound : float, optional
        Clip of the commanded forces [N] (equal authority).

    Returns
    -------
    list of Contender
        In increasing seed order; ``info`` holds ``seed``, ``seeds_group``
        (``"LQR"``), ``seeds_folder``, ``lqr_file`` and its digest.

    Raises
    ------
    ValueError
        The loader's one-line messages, prefixed by ``lqr_file FOLDER``; an
        ABCF seeds folder.
    """
    from tuning.seeds.summary import read_seeds as load_seeds

    folder = Path(folder)
    try:
        seeds = load_seeds(folder)
    except ValueError as exc:
        raise prefixed(exc, f"lqr_file {folder}: ", "lqr_file") from None
    if seeds.controller != "lqr":
        raise SettingError(f"lqr_file {folder}: holds ABCF seeds, not a tuned LQR: pass it with "
                           "abc, or tune the LQR with python -m tuning.abc --controller lqr "
                           "--seeds", "lqr_file", "abc")
    if not seeds.seeds:
        raise SettingError(f"lqr_file {folder}: no seed of this run has tuned weights "
                           f"(seeds {list(seeds.failed_seeds)} found no finite cost)",
                           "lqr_file")
    parameters = parameters or Parameters()
    now = parameters.to_flat()
    out = []
    for s in seeds.seeds:
        r = seeds.results[s]
        c = tuned_lqr(r, parameters, force_bound, f"tuned weights of seed {s} from {folder}",
                      name=LQR_GROUP.contender_name(s))
        info: dict[str, Any] = {"seed": s, "seeds_group": LQR_SEEDS, "seeds_folder": str(folder),
                                "lqr_file": str(r.path),
                                "lqr_sha256": hashlib.sha256(Path(r.path).read_bytes()
                                                             ).hexdigest()}
        note = _parameter_note(r.data.get("parameters"), now)
        if note:
            info["note"] = "; ".join(filter(None, (c.info.get("note"), note)))
        out.append(replace(c, info={**c.info, **info}))
    if seeds.failed_seeds:
        out[0] = replace(out[0], info={**out[0].info, "note": (
            f"seeds {list(seeds.failed_seeds)} of {folder} found no finite cost and are "
            "left out")})
    return out


def group_of(contender: Contender) -> str | None:
    """The label of the seeds group a contender belongs to.

    Parameters
    ----------
    contender : Contender
        A contender of a comparison.

    Returns
    -------
    str or None
        ``info["seeds_group"]`` of a seed contender (``"ABCF"`` when it has a
        seed and no group), None for a contender without a seed.
    """
    if "seed" not in contender.info:
        return None
    return contender.info.get("seeds_group", ABCF_SEEDS)


def seed_contender_names(result: Any, group: SeedsGroup | str | None = None) -> list[str]:
    """Names of a comparison's seed contenders.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.
    group : SeedsGroup or str, optional
        Only this group's (``"ABCF"``, ``"LQR"``); default every group's.

    Returns
    -------
    list of str
        In the order of the contenders.
    """
    label = group.label if isinstance(group, SeedsGroup) else group
    return [c.name for c in result.contenders
            if group_of(c) is not None and (label is None or group_of(c) == label)]


def seeds_groups(result: Any) -> list[SeedsGroup]:
    """The seeds groups with contenders in a comparison.

    Parameters
    ----------
    result : ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    list of SeedsGroup
        In the order of :data:`GROUPS`; empty without seed contenders.
    """
    present = {group_of(c) for c in result.contenders}
    return [g for g in GROUPS if g.label in present]


def has_seeds(result: Any) -> bool:
    """Whether a comparison holds seed contenders (ABCF or LQR).

    Parameters
    ----------
    result : analysis.comparison.run.ComparisonResult
        From :func:`analysis.comparison.run.compare`.

    Returns
    -------
    bool
    """
    return bool(seed_contender_names(result))
