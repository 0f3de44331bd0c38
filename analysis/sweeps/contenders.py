"""The contenders of a sweep as picklable specifications.

A :class:`ContenderSpec` is what a worker needs to build a vehicle of
:mod:`analysis.contenders` (passive, ABCF, LQR): plain, hashable data, never
CasADi objects. The ABCF centres come from an ``abc_result.json``
(:func:`tuning.results.load_abc_result`) or the paper's Table 3
(:data:`fuzzy.abcf.TABLE3`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from fuzzy.abcf import TABLE3, ClosedLoopSettings
from model.cli import DEFAULT_WORKERS
from model.parameters import Parameters

from ..options import CONTENDER_KINDS, DEFAULT_FORCE_BOUND
from .spec import SIGNALS, Items, as_items, parameter_overrides

if TYPE_CHECKING:  # pragma: no cover
    from model.batch import BatchCostRunner
    from model.compiled import CompileOptions

    from ..contenders import Contender

__all__ = ["ContenderSpec", "contender_specs"]

_NAMES = {"passive": "passive", "abcf": "ABCF", "lqr": "LQR"}
_SOURCES = {"passive": "passive plant", "abcf": "paper Table 3", "lqr": "analysis.lqr defaults"}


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
        Weights passed to :func:`analysis.lqr.design_lqr` (default: its own).
    design_overrides : tuple of (str, float)
        Parameters (flat names) the LQR is designed for.
    force_bound : float, optional
        Commanded forces of the ABCF and LQR clipped to ``+-force_bound`` [N]
        (equal authority, docs/comparison.md); None: the LQR at ``A_p P_s``.
    label : str
        Name in tables and legends (default by kind; ``"LQR-Bryson"`` for
        the hand-set LQR beside a tuned one).
    lqr_model : str
        Design model of the LQR (:func:`analysis.lqr.design_model`).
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

    def __post_init__(self) -> None:
        if self.kind not in CONTENDER_KINDS:
            raise _unknown(self.kind)

    @property
    def name(self) -> str:
        """Label in tables and legends."""
        return self.label or _NAMES[self.kind]

    def build(self) -> "Contender":
        """The :class:`analysis.contenders.Contender` (builds CasADi functions)."""
        from .. import contenders
        if self.kind == "passive":
            return contenders.passive()
        if self.kind == "abcf":
            centres = None if self.centres is None else np.asarray(self.centres, float)
            return contenders.abcf(centres, self.closed_loop, self.source or _SOURCES["abcf"],
                                   force_bound=self.force_bound)
        from ..lqr import design_lqr
        params = Parameters().with_overrides(dict(self.design_overrides))
        weights = dict(self.lqr_weights) if self.lqr_weights is not None else None
        return contenders.lqr(design_lqr(params, weights, model=self.lqr_model),
                              force_bound=self.force_bound, name=self.name,
                              source=self.source or _SOURCES["lqr"])

    def cost_runner(self, workers: int = DEFAULT_WORKERS,
                    compile: CompileOptions | None = None) -> BatchCostRunner:
        """Compiled batch runner of this contender integrating :data:`SIGNALS`."""
        return self.build().cost_runner(SIGNALS, workers, compile)

    def key_material(self) -> dict[str, Any]:
        """What identifies the contender's numbers (provenance without labels)."""
        cl = None if self.closed_loop is None else dataclasses.asdict(self.closed_loop)
        out = {"kind": self.kind, "centres": self.centres, "closed_loop": cl,
               "lqr_weights": None if self.lqr_weights is None else dict(self.lqr_weights),
               "design_overrides": dict(self.design_overrides),
               "force_bound": self.force_bound}
        if self.lqr_model != "reduced":
            out["lqr_model"] = self.lqr_model
        return out

    def provenance(self) -> dict[str, Any]:
        """JSON-able provenance for result files."""
        out = self.key_material()
        out["name"] = self.name
        out["source"] = self.source or _SOURCES[self.kind]
        return out


def _abcf_spec(abc: str | Path | None, force_bound: float | None = None) -> ContenderSpec:
    """ABCF from an ``abc_result.json``, or the paper's Table 3 without one."""
    if abc is None:
        centres, settings, source = TABLE3, ClosedLoopSettings(), \
            "paper Table 3 (no --abc file given)"
    else:
        from ..options import read_abc_file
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
        ``abc_result.json`` of ``python -m tuning.abc``; without it ABCF uses
        the paper's Table 3 centres with the default closed-loop settings.
    parameters : Parameters, optional
        Parameters the LQR is designed for (default: the paper's).
    lqr_weights : mapping, optional
        Weights of :func:`analysis.lqr.design_lqr` (default: its own).
    lqr : path, optional
        ``abc_result.json`` of ``python -m tuning.abc --controller lqr``: the
        ``LQR`` contender uses its tuned weights and the Bryson LQR is added
        beside it as ``LQR-Bryson``.
    force_bound : float or None
        Equal authority: every controller's forces within ``+-force_bound`` [N]
        (default :data:`analysis.options.DEFAULT_FORCE_BOUND`).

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
        elif k == "abcf":
            out.append(_abcf_spec(abc, force_bound))
        elif k == "lqr":
            design = as_items(parameter_overrides(parameters))
            if lqr is not None:
                from ..options import read_lqr_file
                tuned = read_lqr_file(lqr)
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
