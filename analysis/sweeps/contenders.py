"""The contenders of a sweep as picklable specifications.

A :class:`ContenderSpec` is what a worker needs to build a vehicle of
:mod:`analysis.contenders` (passive, ABCF, LQR): plain, hashable data, never
CasADi objects. The ABCF centres come from an ``abc_result.json``
(:func:`tuning.results.load_abc_result`) or the paper's Table 3
(:data:`model.controllers.abcf.TABLE3`). A seeds folder (``python -m tuning.abc --seeds``,
:func:`tuning.seeds.summary.read_seeds`) gives one contender per seed, labelled
``"ABCF s<N>"`` (``"LQR s<N>"`` for a tuned-LQR seeds folder) with its
``group`` and ``seed``; the sweeps show each group as mean and spread over its
seeds (:func:`analysis.sweeps.stats.seeds_spread`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from model.controllers.abcf import TABLE3, ClosedLoopSettings
from model.compute.batch import DEFAULT_WORKERS
from model.parameters import Parameters
from model.workbench.errors import SettingError, prefixed
from tuning.result_kinds import is_seeds_folder

from analysis.options import CONTENDER_KINDS, DEFAULT_FORCE_BOUND
from analysis.sweeps.spec import SIGNALS, Items, as_items, parameter_overrides

if TYPE_CHECKING:  # pragma: no cover
    from model.compute.batch import BatchCostRunner
    from model.compute.compiled import CompileOptions

    from analysis.contenders import Contender

__all__ = ["ContenderSpec", "contender_specs", "seed_specs"]

_NAMES = {"passive": "passive", "abcf": "ABCF", "lqr": "LQR"}
_SOURCES = {"passive": "passive plant", "abcf": "paper Table 3", "lqr": "model.controllers.lqr defaults"}


def _unknown(kind: Any) -> ValueError:
    return ValueError(f"unknown contender {kind!r}; valid: " + ", ".join(CONTENDER_KINDS))


@dataclass(frozen=True)
class ContenderSpec:
    """What a worker needs to build a contender: plain, hashable, picklable data.

    Parameters
    ----------
    kind : {"passive", "abcf", "lqr"}
        One of :data:`analysis.options.CONTENDER_KINDS`.
    centres : tuple of 5 tuples of 7 float, optional
        ABCF output centres [N] (controller by controller).
    closed_loop : ClosedLoopSettings, optional
        ABCF closed-loop settings (gains, inference, actuator reading).
    source : str
        Where the centres come from (shown in results, not in the cache key).
    lqr_weights : tuple of (str, float), optional
        Weights passed to :func:`model.controllers.lqr.design_lqr` (default: its own).
    design_overrides : tuple of (str, float)
        Parameters (flat names) the LQR is designed for.
    force_bound : float, optional
        Commanded forces of the ABCF and LQR clipped to ``+-force_bound`` [N]
        (equal authority, docs/comparison.md); None: the LQR at ``A_p P_s``.
    label : str
        Name in tables and legends (default by kind; ``"LQR-Bryson"`` for
        the hand-set LQR beside a tuned one).
    lqr_model : str
        Design model of the LQR (:func:`model.controllers.lqr.design_model`).
    seed : int, optional
        The tuning seed of a contender read from a seeds folder.
    group : str
        The contender over the seeds it belongs to (``"ABCF"``, ``"LQR"``),
        or "" for a single contender.
    seeds_folder : str
        The seeds folder it was read from (shown, not in the cache key).
    """

    kind: str
    centres: tuple[tuple[float, ...], ...] | None = None
    closed_loop: ClosedLoopSettings | None = None
    source: str = ""
    lqr_weights: Items | None = None
    design_overrides: Items = ()
    force_bound: float | None = None
    label: str = ""
    lqr_model: str = "reduced"
    seed: int | None = None
    group: str = ""
    seeds_folder: str = ""

    def __post_init__(self) -> None:
        if self.kind not in CONTENDER_KINDS:
            raise _unknown(self.kind)

    @property
    def name(self) -> str:
        """Label in tables and legends."""
        return self.label or _NAMES[self.kind]

    def build(self) -> "Contender":
        """The :class:`analysis.contenders.Contender` (builds CasADi functions); a seed's
        is named by its label and has ``info["seed"]`` (as
        :mod:`analysis.comparison.seeds` reads it).

        Returns
        -------
        analysis.contenders.Contender
        """
        c = self._build()
        if self.seed is None:
            return c
        return dataclasses.replace(c, name=self.name, info={
            **c.info, "seed": self.seed, "seeds_folder": self.seeds_folder})

    def _build(self) -> "Contender":
        from analysis import contenders
        if self.kind == "passive":
            return contenders.passive()
        if self.kind == "abcf":
            centres = None if self.centres is None else np.asarray(self.centres, float)
            return contenders.abcf(centres, self.closed_loop, self.source or _SOURCES["abcf"],
                                   force_bound=self.force_bound)
        from model.controllers.lqr import design_lqr
        params = Parameters().with_overrides(dict(self.design_overrides))
        weights = dict(self.lqr_weights) if self.lqr_weights is not None else None
        return contenders.lqr(design_lqr(params, weights, model=self.lqr_model),
                              force_bound=self.force_bound, name=self.name,
                              source=self.source or _SOURCES["lqr"])

    def cost_runner(self, workers: int = DEFAULT_WORKERS,
                    compile: CompileOptions | None = None) -> BatchCostRunner:
        """Compiled batch runner of this contender integrating :data:`SIGNALS`.

        Parameters
        ----------
        workers : int
            Threads of one batch.
        compile : CompileOptions, optional
            How the runner is compiled (default :class:`model.compute.compiled.CompileOptions`).

        Returns
        -------
        BatchCostRunner
        """
        return self.build().cost_runner(SIGNALS, workers, compile)

    def key_material(self) -> dict[str, Any]:
        """What identifies the contender's numbers (provenance without labels).

        Returns
        -------
        dict
            JSON-able; part of the cache key (:func:`analysis.sweeps.cache.cache_key`).
        """
        cl = None if self.closed_loop is None else dataclasses.asdict(self.closed_loop)
        out = {"kind": self.kind, "centres": self.centres, "closed_loop": cl,
               "lqr_weights": None if self.lqr_weights is None else dict(self.lqr_weights),
               "design_overrides": dict(self.design_overrides),
               "force_bound": self.force_bound}
        if self.lqr_model != "reduced":
            out["lqr_model"] = self.lqr_model
        return out

    def provenance(self) -> dict[str, Any]:
        """JSON-able provenance for result files.

        Returns
        -------
        dict
        """
        out = self.key_material()
        out["name"] = self.name
        out["source"] = self.source or _SOURCES[self.kind]
        if self.group:
            out["group"] = self.group
            out["seed"] = self.seed
        return out


def seed_specs(folder: str | Path, kind: str = "abcf", force_bound: float | None = None,
               design_overrides: Items = ()) -> tuple[tuple[ContenderSpec, ...], str | None]:
    """One contender per seed of a seeds folder, in increasing seed order.

    Parameters
    ----------
    folder : path
        The ``--out`` of ``python -m tuning.abc --seeds`` (ABCF) or of
        ``--controller lqr --seeds`` (LQR, when :func:`tuning.seeds.summary.read_seeds`
        reads it: each seed's result then has ``weights``).
    kind : {"abcf", "lqr"}
        Which controller the folder holds.
    force_bound : float, optional
        Clip every seed's commanded forces to ``+-force_bound`` [N]
        (None: no common bound).
    design_overrides : tuple of (str, float)
        Parameters the LQR is designed for.

    Returns
    -------
    specs : tuple of ContenderSpec
        Labelled ``"<GROUP> s<N>"``, ``group`` ``"ABCF"`` or ``"LQR"``.
    note : str or None
        The seeds left out (no finite cost), if any.

    Raises
    ------
    ValueError
        The loader's one-line messages, prefixed by the setting (``abc``, ``lqr``).
    """
    from tuning.seeds.summary import read_seeds as load_seeds

    option, group = ("abc", "ABCF") if kind == "abcf" else ("lqr", "LQR")
    try:
        seeds = load_seeds(folder)
    except ValueError as exc:
        raise prefixed(exc, f"{option} {folder}: ", option) from None
    if not seeds.seeds:
        raise SettingError(f"{option} {folder}: no seed of this run has a tuned result "
                           f"(seeds {list(seeds.failed_seeds)} found no finite cost)", option)
    out = []
    for s in seeds.seeds:
        r = seeds.results[s]
        source = f"seed {s} of {folder}"
        label = f"{group} s{s}"
        if kind == "abcf":
            centres = getattr(r, "centres", None)
            if centres is None:
                raise SettingError(f"{option} {folder}: seed {s} holds no ABCF centres",
                                   option)
            out.append(ContenderSpec("abcf", tuple(map(tuple, np.asarray(centres, float)
                                                       .tolist())),
                                     r.closed_loop, source, force_bound=force_bound,
                                     label=label, seed=int(s), group=group,
                                     seeds_folder=str(folder)))
        else:
            weights = getattr(r, "weights", None)
            if not isinstance(weights, Mapping):
                raise SettingError(f"{option} {folder}: seed {s} holds no tuned LQR weights",
                                   option)
            out.append(ContenderSpec("lqr", lqr_weights=as_items(
                {n: v for n, v in weights.items() if n != "outputs"}),
                design_overrides=design_overrides, force_bound=force_bound,
                source=f"tuned weights of {source}",
                lqr_model=getattr(r, "design_model", "reduced"), label=label, seed=int(s),
                group=group, seeds_folder=str(folder)))
    note = (f"{group} seeds folder {folder}: seeds {list(seeds.failed_seeds)} found no finite "
            "cost and are left out") if seeds.failed_seeds else None
    return tuple(out), note


def _abcf_spec(abc: str | Path | None, force_bound: float | None = None) -> ContenderSpec:
    """ABCF from an ``abc_result.json``, or the paper's Table 3 without one."""
    if abc is None:
        centres, settings, source = TABLE3, ClosedLoopSettings(), \
            "paper Table 3 (no --abc file given)"
    else:
        from analysis.options import read_abc_file
        result = read_abc_file(abc)
        centres, settings = result.centres, result.closed_loop
        source = str(abc)
    return ContenderSpec("abcf", tuple(map(tuple, np.asarray(centres, float).tolist())),
                         settings, source, force_bound=force_bound)


def contender_specs(kinds: str | Sequence[str] = CONTENDER_KINDS, abc: str | Path | None = None,
                    parameters: Parameters | None = None,
                    lqr_weights: Mapping[str, float] | None = None,
                    lqr: str | Path | None = None,
                    force_bound: float | None = DEFAULT_FORCE_BOUND
                    ) -> tuple[ContenderSpec, ...]:
    """Specifications of the contenders to compare.

    Parameters
    ----------
    kinds : str or sequence of str
        Some of :data:`analysis.options.CONTENDER_KINDS` (a comma-separated
        string or a sequence).
    abc : path, optional
        ``abc_result.json`` of ``python -m tuning.abc``, or a seeds folder
        (one ABCF contender per seed, :func:`seed_specs`); without it ABCF uses
        the paper's Table 3 centres with the default closed-loop settings.
    parameters : Parameters, optional
        Parameters the LQR is designed for (default: the paper's).
    lqr_weights : mapping, optional
        Weights of :func:`model.controllers.lqr.design_lqr` (default: its own).
    lqr : path, optional
        ``abc_result.json`` of ``python -m tuning.abc --controller lqr``: the
        ``LQR`` contender uses its tuned weights and the Bryson LQR is added
        beside it as ``LQR-Bryson``; a seeds folder gives one LQR per seed.
    force_bound : float or None
        Equal authority: every controller's forces within ``+-force_bound`` [N]
        (default :data:`analysis.options.DEFAULT_FORCE_BOUND`).

    Returns
    -------
    tuple of ContenderSpec
        In the order of ``kinds`` (a kind given twice counts once); a seeds folder
        gives one per seed, a tuned LQR is followed by the Bryson LQR.

    Raises
    ------
    ValueError
        For an unknown kind, an empty list or a bad ``abc`` file.
    """
    kinds = [k.strip().lower() for k in (kinds.split(",") if isinstance(kinds, str) else kinds)
             if k.strip()]
    if not kinds:
        raise ValueError("no contender selected; valid: " + ", ".join(CONTENDER_KINDS))
    out = []
    for k in dict.fromkeys(kinds):
        if k == "passive":
            out.append(ContenderSpec("passive"))
        elif k == "abcf" and is_seeds_folder(abc):
            out.extend(seed_specs(abc, "abcf", force_bound)[0])
        elif k == "abcf":
            out.append(_abcf_spec(abc, force_bound))
        elif k == "lqr":
            design = as_items(parameter_overrides(parameters))
            if lqr is not None and is_seeds_folder(lqr):
                out.extend(seed_specs(lqr, "lqr", force_bound, design)[0])
                out.append(ContenderSpec("lqr", lqr_weights=None if lqr_weights is None
                                         else as_items(lqr_weights), design_overrides=design,
                                         force_bound=force_bound, label="LQR-Bryson"))
            elif lqr is not None:
                from analysis.options import read_lqr_file
                tuned = read_lqr_file(lqr, "lqr")
                out.append(ContenderSpec("lqr", lqr_weights=as_items(
                    {n: v for n, v in tuned.weights.items() if n != "outputs"}),
                                         design_overrides=design, force_bound=force_bound,
                                         source=f"tuned weights from {lqr}",
                                         lqr_model=tuned.design_model))
                out.append(ContenderSpec("lqr", lqr_weights=None if lqr_weights is None
                                         else as_items(lqr_weights), design_overrides=design,
                                         force_bound=force_bound, label="LQR-Bryson"))
            else:
                out.append(ContenderSpec("lqr", lqr_weights=None if lqr_weights is None
                                         else as_items(lqr_weights), design_overrides=design,
                                         force_bound=force_bound))
        else:
            raise _unknown(k)
    return tuple(out)
