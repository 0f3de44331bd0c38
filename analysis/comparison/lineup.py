"""The contenders of a comparison: passive, ABCF and LQR, from result files or the paper.

:func:`default_contenders` makes the vehicles ``python -m analysis.compare``
compares, at equal authority: the ABCF centres of an ``abc_result.json``
(read by :func:`analysis.options.read_abc_file`), of every seed of a seeds
folder (:func:`analysis.comparison.seeds.seeds_contenders`) or the paper's
Table 3; the LQR tuned (``--lqr``) or hand-set (Bryson).
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping, Sequence

from model.controllers.lqr import DEFAULT_FORCE_BOUND
from model.parameters import Parameters
from model.workbench.errors import SettingError
from tuning.result_kinds import is_seeds_folder

from analysis.comparison.seeds import lqr_seeds_contenders, seeds_contenders
from analysis.contenders import Contender, abcf, passive, tuned_lqr
from analysis.contenders import lqr as lqr_contender
from analysis.options import read_abc_file, read_lqr_file

__all__ = ["PAPER_CENTRES_NOTE", "default_contenders"]

PAPER_CENTRES_NOTE = ("ABCF uses the paper's Table 3 centres, NOT a tuned result of this "
                      "project (pass --abc abc_result.json from python -m tuning.abc)")


def _abc_contender(path: str | Path, parameters: Any,
                   force_bound: float | None = None, option: str = "abc") -> Contender:
    path = Path(path)
    result = read_abc_file(path, option)
    info: dict[str, Any] = {"abc_file": str(path),
                            "abc_sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    tuned_with = result.data.get("parameters")
    if isinstance(tuned_with, Mapping):
        now = parameters.to_flat()
        diff = {k: (tuned_with[k], now[k]) for k in now
                if k in tuned_with and isinstance(tuned_with[k], (int, float))
                and not math.isclose(float(tuned_with[k]), now[k], rel_tol=1e-12)}
        if diff:
            info["note"] = ("ABCF centres were tuned with other parameters: "
                            + ", ".join(f"{k} {a:g} (tuned) vs {b:g}" for k, (a, b) in diff.items()))
    c = abcf(result.centres, result.closed_loop, source=f"tuned centres from {path}",
             force_bound=force_bound)
    return replace(c, info={**c.info, **info})


def _lqr_tuned_contender(path: str | Path, parameters: Any,
                         force_bound: float | None) -> Contender:
    """The LQR of a ``tuning.abc --controller lqr`` result, designed for ``parameters``."""
    path = Path(path)
    c = tuned_lqr(read_lqr_file(path), parameters, force_bound, f"tuned weights from {path}")
    info = {"lqr_file": str(path), "lqr_sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    return replace(c, info={**c.info, **info})


def default_contenders(parameters: Any = None, abc: str | Path | None = None,
                       lqr: bool = True, lqr_file: str | Path | None = None,
                       force_bound: float | None = DEFAULT_FORCE_BOUND,
                       also: Sequence[str | Path] = ()) -> tuple[Contender, ...]:
    """Passive, ABCF and (optionally) LQR, at equal authority.

    Parameters
    ----------
    parameters : Parameters, optional
        Plant parameters (default: the paper's); the LQR is designed for them.
    abc : str or Path, optional
        An ``abc_result.json`` of ``python -m tuning.abc``: the ABCF centres
        and closed-loop settings come from it. Without it ABCF uses the
        paper's Table 3 centres and its ``info["note"]`` says so. A seeds
        folder (``python -m tuning.abc --seeds``) gives one ABCF per seed
        (:func:`analysis.comparison.seeds.seeds_contenders`).
    lqr : bool
        Include the LQR contender (:func:`lqr`).
    lqr_file : str or Path, optional
        An ``abc_result.json`` of ``python -m tuning.abc --controller lqr``:
        the ``"LQR"`` contender uses its tuned weights, and the hand-set
        Bryson LQR is shown beside it as ``"LQR-Bryson"``. A seeds folder of
        ``--controller lqr --seeds`` gives one tuned LQR per seed, ``"LQR
        s<N>"`` (:func:`analysis.comparison.seeds.lqr_seeds_contenders`), with the
        Bryson LQR once beside them. Without it ``"LQR"`` is the Bryson design.
    force_bound : float or None
        Every controller's commanded forces are clipped to ``+-force_bound``
        [N] (default :data:`analysis.options.DEFAULT_FORCE_BOUND`, the ABCF
        centre bound); None leaves the LQR at ``A_p P_s`` and the ABCF
        unclipped.
    also : sequence of str or Path
        More ``abc_result.json`` files (``--abc-also``), one ABCF contender each
        after the first, named ``"ABCF (<folder>)"`` (e.g. a composite-cost tuning).

    Returns
    -------
    tuple of Contender
        ``(passive, ABCF[, LQR[, LQR-Bryson]])``, or with seeds folders
        ``(passive, ABCF s<N> ..., LQR s<N> ..., LQR-Bryson)``.

    Raises
    ------
    ValueError
        A missing or malformed ``abc`` file (from
        :func:`tuning.results.read_result`).
    """
    parameters = parameters or Parameters()
    if abc is not None and is_seeds_folder(abc):
        abcf_cs = seeds_contenders(abc, parameters, force_bound)
    elif abc is not None:
        abcf_cs = [_abc_contender(abc, parameters, force_bound)]
    else:
        c = abcf(source="paper Table 3 (not a tuned result)", force_bound=force_bound)
        abcf_cs = [replace(c, info={**c.info, "note": PAPER_CENTRES_NOTE})]
    out = [passive(), *abcf_cs]
    for path in also:
        c = _abc_contender(path, parameters, force_bound, "also")
        out.append(replace(c, name=f"ABCF ({Path(path).resolve().parent.name})"))
    if len({c.name for c in out}) != len(out):
        raise SettingError("also: two ABCF results from folders of the same name; give "
                           "each its own folder name", "also")
    if lqr and lqr_file is not None and is_seeds_folder(lqr_file):
        out.extend(lqr_seeds_contenders(lqr_file, parameters, force_bound))
        out.append(lqr_contender(parameters=parameters, force_bound=force_bound,
                                 name="LQR-Bryson"))
    elif lqr and lqr_file is not None:
        out.append(_lqr_tuned_contender(lqr_file, parameters, force_bound))
        out.append(lqr_contender(parameters=parameters, force_bound=force_bound,
                                 name="LQR-Bryson"))
    elif lqr:
        out.append(lqr_contender(parameters=parameters, force_bound=force_bound))
    return tuple(out)
