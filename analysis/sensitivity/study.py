"""The sensitivity study: which tuning jobs to run, and what they say.

One job is run by :func:`analysis.sensitivity.outcomes.run_study_job` (the tuning
library's :func:`tuning.job.run_into_folder`), the study's jobs by
:func:`analysis.sensitivity.run.run_jobs`; :mod:`analysis.sensitivity.summary`
says what they found.

Each point of the study is one tuning job, the job of ``python -m tuning.abc``
with one setting the paper does not give changed (:data:`PARAMETERS`), for one
seed and one controller: its :class:`tuning.settings.TuningSettings` and the
plant parameters it overrides (``--set NAME=VALUE``). Each job writes its own
result set (:mod:`tuning.results`) into a job folder named by a hash of its
settings, its parameter overrides and the source that shapes the numbers
(:func:`job_key`), so a finished job is read back, never rerun (the study
resumes from its job folders, and a job stopped half-way resumes from its own
checkpoint).

The setting's nominal value gives the same settings as no setting, so the
nominal runs are shared by every parameter. A parameter that does not apply
to a controller (the fuzzy input gains for the LQR) gives that controller's
nominal run at every value.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence


from model.controllers.abcf import ClosedLoopSettings
from model.parameters import Parameters
from model.roads.profiles import TRAINING_FREQUENCY
from model.workbench.errors import SettingError
from model.workbench.files import jsonable, package_versions
from model.workbench.validation import require_distinct, require_positive
from model.workbench.fingerprint import source_fingerprint

from tuning.settings import DEFAULT_BOUNDS, TuningSettings

__all__ = ["Setting", "PARAMETERS", "CONTROLLERS", "DEFAULT_FACTORS", "QUICK", "Budget", "Job",
           "base_settings", "plan_jobs", "job_key", "code_fingerprint"]

_ROOT = Path(__file__).resolve().parents[2]

CONTROLLERS = ("abcf", "lqr")
"""Controllers re-tuned at every point (``python -m tuning.abc --controller``)."""

DEFAULT_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)
"""Default values of a setting: these factors times its nominal value."""

QUICK = {"factors": (0.5, 1.0, 2.0), "seeds": (0,), "cycles": 5}
"""``--quick``: three values per setting, one seed, 5 ABC cycles."""

Variation = Callable[[TuningSettings, float], tuple[TuningSettings, dict[str, float],
                                                    tuple[str, ...]]]
"""A setting's value applied to a job: ``(settings, value) -> (settings, parameter
overrides, the equivalent python -m tuning.abc arguments)``."""


@dataclass(frozen=True)
class Setting:
    """A setting the paper does not give, varied by the study.

    Attributes
    ----------
    name : str
        Name on the command line of the study (``--parameters``).
    label : str
        Axis label, with its unit.
    nominal : float
        The workbench's default (SI units, or N for the bound).
    scale : float
        Factor from SI to the unit of ``label`` (e.g. 1000 for mm).
    abcf : callable
        ``(settings, value) -> (settings, overrides, arguments)`` of the ABCF
        job: its tuning settings, its plant parameter overrides (flat names)
        and the equivalent ``tuning.abc`` arguments.
    lqr : callable or None
        The same for the LQR job; None: not an LQR setting.
    """

    name: str
    label: str
    nominal: float
    scale: float
    abcf: Variation
    lqr: Variation | None = None

    def values(self, factors: Sequence[float] = DEFAULT_FACTORS) -> tuple[float, ...]:
        """The study's values: ``factors`` times the nominal value.

        Parameters
        ----------
        factors : sequence of float
            Multiples of the nominal value [-].

        Returns
        -------
        tuple of float
            The values, in the units of the setting.

        Raises
        ------
        SettingError
            A factor given twice (the same jobs twice), naming ``factors``.
        """
        try:
            require_distinct("factors", tuple(float(f) for f in factors))
        except ValueError as exc:
            raise SettingError(str(exc), "factors") from None
        return tuple(float(f) * self.nominal for f in factors)

    def vary(self, controller: str, value: float, settings: TuningSettings
             ) -> tuple[TuningSettings, dict[str, float], tuple[str, ...]]:
        """``settings`` with ``value`` set for ``controller`` (unchanged at the nominal
        value, or when the setting does not apply).

        Parameters
        ----------
        controller : str
            ``"abcf"`` or ``"lqr"``.
        value : float
            The setting's value, in its units.
        settings : TuningSettings
            The job's settings without this setting (:func:`base_settings`).

        Returns
        -------
        settings : TuningSettings
            The job's settings.
        overrides : dict of str to float
            Plant parameters set (flat names of :class:`model.parameters.Parameters`).
        arguments : tuple of str
            The equivalent ``tuning.abc`` arguments; empty, as ``overrides``, at the
            nominal value or when the setting does not apply to ``controller``.
        """
        if math.isclose(value, self.nominal, rel_tol=1e-12, abs_tol=0.0):
            return settings, {}, ()
        make = self.abcf if controller == "abcf" else self.lqr
        return (settings, {}, ()) if make is None else make(settings, float(value))


def _gain(name: str, option: str) -> Variation:
    """An input gain of the fuzzy controllers (a field of ClosedLoopSettings)."""
    return lambda s, v: (replace(s, closed_loop=replace(s.closed_loop, **{name: v})), {},
                         (option, repr(v)))


def _centre_bound(s: TuningSettings, v: float):
    return replace(s, bounds=(-v, v)), {}, ("--bounds", repr(-v), repr(v))


def _force_bound(s: TuningSettings, v: float):
    return replace(s, lqr=replace(s.lqr, force_bound=v)), {}, ("--force-bound", repr(v))


def _set(name: str) -> Variation:
    """A plant parameter (``--set NAME=VALUE``)."""
    return lambda s, v: (s, {name: v}, ("--set", f"{name}={v!r}"))


def _settings() -> dict[str, Setting]:
    h = Parameters().hydraulics
    cl = ClosedLoopSettings()
    bound = max(abs(b) for b in DEFAULT_BOUNDS)   # the centre bound of python -m tuning.abc
    return {s.name: s for s in (
        Setting("g_e", "error gain g_e [1/m]", float(cl.gain_e), 1.0,
                _gain("gain_e", "--gain-e")),
        Setting("g_de", "error-rate gain g_de [s/m]", float(cl.gain_de), 1.0,
                _gain("gain_de", "--gain-de")),
        Setting("bound", "centre bound = force bound [N]", bound, 1.0, _centre_bound,
                _force_bound),
        Setting("x_v_max", "valve opening limit x_v,max [mm]", h.x_v_max, 1e3,
                _set("x_v_max"), _set("x_v_max")),
        Setting("mu", "friction mu [N]", h.mu, 1.0, _set("mu"), _set("mu")),
        Setting("tau_F", "force-loop time constant tau_F [ms]", h.tau_F, 1e3,
                _set("tau_F"), _set("tau_F")),
    )}


PARAMETERS: Mapping[str, Setting] = _settings()
"""The settings varied, by name (``docs/sensitivity.md``)."""


@dataclass(frozen=True)
class Budget:
    """What every job of the study changes in the defaults of ``python -m tuning.abc``, checked
    against the tuning's limits when made (food sources at least 2, ...).

    Attributes
    ----------
    cycles : int or None
        ABC cycles (``--cycles``); None: the default, 30.
    food_sources : int or None
        Food sources (``--food-sources``); None: the default, 20.
    horizon : float or None
        Training horizon [s] (``--horizon``); None: the default, three periods.
    """

    cycles: int | None = None
    food_sources: int | None = None
    horizon: float | None = None

    def __post_init__(self) -> None:
        if self.horizon is not None:
            try:
                require_positive("horizon", self.horizon, "s")
            except ValueError as exc:
                raise SettingError(str(exc), "horizon") from None
        for name, keyword in (("cycles", "cycles"), ("food_sources", "n_food")):
            if getattr(self, name) is not None:
                try:  # the tuning's own rules (tuning.settings), in the budget's words
                    TuningSettings(**{keyword: getattr(self, name)})
                except ValueError as exc:
                    raise SettingError(str(exc).replace(keyword, name, 1), name) from None

    def changes(self) -> dict[str, Any]:
        """The :class:`tuning.settings.TuningSettings` keywords of the budget.

        Returns
        -------
        dict
            ``cycles``, ``n_food`` and ``periods`` [periods of the training road], those set.
        """
        out: dict[str, Any] = {}
        if self.cycles is not None:
            out["cycles"] = self.cycles
        if self.food_sources is not None:
            out["n_food"] = self.food_sources
        if self.horizon is not None:
            out["periods"] = self.horizon * TRAINING_FREQUENCY   # as tuning.abc --horizon
        return out

    def arguments(self) -> tuple[str, ...]:
        """The equivalent ``tuning.abc`` arguments.

        Returns
        -------
        tuple of str
            ``--cycles N``, ``--food-sources N``, ``--horizon S``, those set.
        """
        out: tuple[str, ...] = ()
        if self.cycles is not None:
            out += ("--cycles", str(self.cycles))
        if self.food_sources is not None:
            out += ("--food-sources", str(self.food_sources))
        if self.horizon is not None:
            out += ("--horizon", repr(float(self.horizon)))
        return out


def base_settings(controller: str, seed: int, budget: Budget = Budget()) -> TuningSettings:
    """The settings of ``python -m tuning.abc [--controller lqr] --seed SEED`` with ``budget``.

    Parameters
    ----------
    controller : str
        ``"abcf"`` (:meth:`TuningSettings.main_job`) or ``"lqr"``
        (:meth:`TuningSettings.literal`, tuned jointly, force bound the largest
        centre bound).
    seed : int
        The tuning's seed.
    budget : Budget
        The cycles, food sources and horizon.

    Returns
    -------
    TuningSettings
        The job's settings before the setting the study varies.
    """
    if controller == "abcf":
        return TuningSettings.main_job(seed=int(seed), **budget.changes())
    if controller == "lqr":
        d = TuningSettings()
        force = max(abs(float(b)) for b in d.bounds)
        return TuningSettings.literal(controller="lqr", mode="joint", seed=int(seed),
                                      lqr=replace(d.lqr, force_bound=force), **budget.changes())
    raise ValueError(f"unknown controller {controller!r}; valid: {', '.join(CONTROLLERS)}")


def code_fingerprint() -> str:
    """Hash of the source that shapes a tuning result.

    Returns
    -------
    str
        16 hexadecimal digits of :func:`model.workbench.fingerprint.source_fingerprint`
        over ``model/``, ``fuzzy/`` and ``tuning/`` with their subpackages (the LQR
        design ``model/controllers/lqr.py`` among them).
    """
    return source_fingerprint(_ROOT, ("model", "fuzzy", "tuning"))


def job_key(settings: TuningSettings, overrides: Mapping[str, float], code: str,
            versions: Mapping[str, str]) -> str:
    """Name of a job's folder: a hash of its settings, its parameter overrides, the code and
    the package versions.

    Parameters
    ----------
    settings : TuningSettings
        The job's settings, hashed in their canonical form
        (:meth:`TuningSettings.to_dict`, as ``abc_result.json`` records them).
    overrides : mapping of str to float
        Plant parameters the job sets (flat names).
    code : str
        The code's fingerprint (:func:`code_fingerprint`).
    versions : mapping of str to str
        Package versions.

    Returns
    -------
    str
        20 hexadecimal digits of the SHA-256 of the four.
    """
    text = json.dumps(jsonable({"settings": settings.to_dict(),
                                "overrides": {k: float(v) for k, v in overrides.items()},
                                "code": code, "versions": dict(versions)}),
                      sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class Job:
    """One tuning job of the study.

    Attributes
    ----------
    controller : str
        ``"abcf"`` or ``"lqr"``.
    parameter : str
        The setting varied (a key of :data:`PARAMETERS`).
    value : float
        Its value [SI units].
    seed : int
        The tuning's seed.
    settings : TuningSettings
        The job's tuning settings.
    overrides : tuple of (str, float)
        Plant parameters it sets (flat names of :class:`model.parameters.Parameters`,
        sorted), on the paper's.
    arguments : tuple of str
        The equivalent ``python -m tuning.abc`` arguments, without ``--out``
        (recorded in ``sensitivity.json`` and in the job's ``abc_result.json``).
    key : str
        The job folder's name (:func:`job_key`).
    """

    controller: str
    parameter: str
    value: float
    seed: int
    settings: TuningSettings
    overrides: tuple[tuple[str, float], ...]
    arguments: tuple[str, ...]
    key: str

    def parameters(self) -> Parameters:
        """The plant parameters of the job's training runs.

        Returns
        -------
        Parameters
            The paper's, with :attr:`overrides`.

        Raises
        ------
        ValueError
            For a non-physical value.
        """
        return Parameters().with_overrides(dict(self.overrides))

    def command(self, resume: bool = False, kernel: str = "auto") -> str:
        """The ``python -m tuning.abc`` command equivalent to the job, as its result records it.

        ``--out`` is the job's key, relative, so that the command is the same
        wherever the job runs (here or on a Dask worker); ``--kernel`` is not
        part of the key (every kernel gives the same results to the last bit).

        Parameters
        ----------
        resume : bool
            The job continues from its folder's checkpoint (``--resume``).
        kernel : str
            The batch kernel (``--kernel``).

        Returns
        -------
        str
            The command line.
        """
        return " ".join(["python -m tuning.abc", *self.arguments, "--workers", "1", "--no-pdf",
                         "--quiet", "--kernel", str(kernel), "--out", self.key,
                         *(("--resume",) if resume else ())])


def plan_jobs(parameters: Sequence[str], values: Mapping[str, Sequence[float]],
              seeds: Sequence[int], controllers: Sequence[str] = CONTROLLERS,
              budget: Budget = Budget(), code: str | None = None,
              versions: Mapping[str, str] | None = None) -> list[Job]:
    """Every (controller, parameter, value, seed) of the study.

    Parameters
    ----------
    parameters : sequence of str
        Keys of :data:`PARAMETERS`.
    values : mapping
        Values of each parameter [SI units].
    seeds : sequence of int
        The tuning seeds of every (controller, parameter, value).
    controllers : sequence of str
        Among :data:`CONTROLLERS`.
    budget : Budget
        What every job changes in the defaults (``--cycles 5`` ...).
    code : str, optional
        The code's fingerprint in the keys (default
        :func:`code_fingerprint`).
    versions : mapping, optional
        Package versions in the keys (default
        :func:`model.workbench.files.package_versions`).

    Returns
    -------
    list of Job
        Jobs with equal settings and overrides share one key (and one run).

    Raises
    ------
    ValueError
        An unknown controller, a parameter, controller, seed or value given twice,
        or a value the tuning settings refuse.
    """
    for setting, entries in (("parameters", parameters), ("controllers", controllers),
                             ("seeds", seeds)):
        try:
            require_distinct(setting, entries)
        except ValueError as exc:
            raise SettingError(str(exc), setting) from None
    for name in parameters:
        try:
            require_distinct(f"values {name}", tuple(float(v) for v in values[name]))
        except ValueError as exc:
            raise SettingError(str(exc), "values") from None
    code = code if code is not None else code_fingerprint()
    versions = versions if versions is not None else package_versions()
    jobs = []
    for controller in controllers:
        if controller not in CONTROLLERS:
            raise ValueError(f"unknown controller {controller!r}; valid: {', '.join(CONTROLLERS)}")
        kind = () if controller == "abcf" else ("--controller", controller)
        for name in parameters:
            setting = PARAMETERS[name]
            for value in values[name]:
                for seed in seeds:
                    settings, overrides, args = setting.vary(
                        controller, value, base_settings(controller, seed, budget))
                    jobs.append(Job(controller, name, float(value), int(seed), settings,
                                    tuple(sorted(overrides.items())),
                                    (*kind, "--seed", str(int(seed)), *args,
                                     *budget.arguments()),
                                    job_key(settings, overrides, code, versions)))
    return jobs
