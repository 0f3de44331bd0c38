"""The sensitivity study: which tuning jobs to run, and what they say.

The jobs are run by :func:`analysis.sensitivity.run.run_jobs`.

Each point of the study is one tuning run, ``python -m tuning.abc`` with one
setting the paper does not give changed (:data:`PARAMETERS`), for one seed
and one controller. The runs are separate processes writing their own result
sets (:mod:`tuning.results`) into a job folder named by a hash of their
arguments and of the source that shapes the numbers (:func:`job_key`), so

- a finished job is read back, never rerun (the study resumes from its job
  folders, and a job stopped half-way resumes from its own checkpoint);
- analysis keeps to its one import from the tuning package,
  :mod:`tuning.results` (``docs/architecture.md``).

The setting's nominal value gives the same arguments as no setting, so the
nominal runs are shared by every parameter. A parameter that does not apply
to a controller (the fuzzy input gains for the LQR) gives that controller's
nominal run at every value.
"""

from __future__ import annotations

import hashlib
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from model.controllers.abcf import ClosedLoopSettings
from model.workbench.files import package_versions
from model.parameters import Parameters
from model.workbench.fingerprint import source_fingerprint

__all__ = ["Setting", "PARAMETERS", "CONTROLLERS", "DEFAULT_FACTORS", "QUICK", "Job",
           "Outcome", "plan_jobs", "job_key", "job_command", "job_outcome",
           "read_outcome", "Summary", "summarise", "code_fingerprint", "EXIT_NO_FINITE_COST",
           "environment"]

_ROOT = Path(__file__).resolve().parents[2]

EXIT_NO_FINITE_COST = 3
"""Exit code of ``python -m tuning.abc`` when no candidate had a finite cost."""

CONTROLLERS = ("abcf", "lqr")
"""Controllers re-tuned at every point (``python -m tuning.abc --controller``)."""

DEFAULT_FACTORS = (0.25, 0.5, 1.0, 2.0, 4.0)
"""Default values of a setting: these factors times its nominal value."""

QUICK = {"factors": (0.5, 1.0, 2.0), "seeds": (0,), "cycles": 5}
"""``--quick``: three values per setting, one seed, 5 ABC cycles."""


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
        Value -> the ``tuning.abc`` arguments for the ABCF run.
    lqr : callable or None
        Value -> the arguments for the LQR run; None: not an LQR setting.
    """

    name: str
    label: str
    nominal: float
    scale: float
    abcf: Callable[[float], tuple[str, ...]]
    lqr: Callable[[float], tuple[str, ...]] | None = None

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
        """
        return tuple(float(f) * self.nominal for f in factors)

    def arguments(self, controller: str, value: float) -> tuple[str, ...]:
        """The ``tuning.abc`` arguments that set ``value`` for ``controller``
        (none at the nominal value, or when the setting does not apply).

        Parameters
        ----------
        controller : str
            ``"abcf"`` or ``"lqr"``.
        value : float
            The setting's value, in its units.

        Returns
        -------
        tuple of str
            The arguments; empty at the nominal value or when the setting
            does not apply to ``controller``.
        """
        if math.isclose(value, self.nominal, rel_tol=1e-12, abs_tol=0.0):
            return ()
        make = self.abcf if controller == "abcf" else self.lqr
        return () if make is None else make(value)


def _set(name: str) -> Callable[[float], tuple[str, ...]]:
    return lambda v: ("--set", f"{name}={v!r}")


def _settings() -> dict[str, Setting]:
    h = Parameters().hydraulics
    cl = ClosedLoopSettings()
    bound = 500.0   # the centre bound of python -m tuning.abc (--bounds)
    return {s.name: s for s in (
        Setting("g_e", "error gain g_e [1/m]", float(cl.gain_e), 1.0,
                lambda v: ("--gain-e", repr(v))),
        Setting("g_de", "error-rate gain g_de [s/m]", float(cl.gain_de), 1.0,
                lambda v: ("--gain-de", repr(v))),
        Setting("bound", "centre bound = force bound [N]", bound, 1.0,
                lambda v: ("--bounds", repr(-v), repr(v)),
                lambda v: ("--force-bound", repr(v))),
        Setting("x_v_max", "valve opening limit x_v,max [mm]", h.x_v_max, 1e3,
                _set("x_v_max"), _set("x_v_max")),
        Setting("mu", "friction mu [N]", h.mu, 1.0, _set("mu"), _set("mu")),
        Setting("tau_F", "force-loop time constant tau_F [ms]", h.tau_F, 1e3,
                _set("tau_F"), _set("tau_F")),
    )}


PARAMETERS: Mapping[str, Setting] = _settings()
"""The settings varied, by name (``docs/sensitivity.md``)."""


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


def job_key(arguments: Sequence[str], code: str, versions: Mapping[str, str]) -> str:
    """Name of a job's folder: a hash of its arguments, the code and the package versions.

    Parameters
    ----------
    arguments : sequence of str
        The ``tuning.abc`` arguments of the job.
    code : str
        The code's fingerprint (:func:`code_fingerprint`).
    versions : mapping of str to str
        Package versions.

    Returns
    -------
    str
        20 hexadecimal digits of the SHA-256 of the three.
    """
    text = repr((tuple(arguments), code, sorted(versions.items())))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class Job:
    """One tuning run of the study.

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
    arguments : tuple of str
        The ``tuning.abc`` arguments, without ``--out``.
    key : str
        The job folder's name (:func:`job_key`).
    """

    controller: str
    parameter: str
    value: float
    seed: int
    arguments: tuple[str, ...]
    key: str


def plan_jobs(parameters: Sequence[str], values: Mapping[str, Sequence[float]],
              seeds: Sequence[int], controllers: Sequence[str] = CONTROLLERS,
              extra: Sequence[str] = (), code: str | None = None,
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
    extra : sequence of str
        Arguments given to every run (the budget, ``--cycles 5`` ...).
    code : str, optional
        The code's fingerprint in the keys (default
        :func:`code_fingerprint`).
    versions : mapping, optional
        Package versions in the keys (default
        :func:`model.workbench.files.package_versions`).

    Returns
    -------
    list of Job
        Jobs with equal arguments share one key (and one run).
    """
    code = code if code is not None else code_fingerprint()
    versions = versions if versions is not None else package_versions()
    jobs = []
    for controller in controllers:
        if controller not in CONTROLLERS:
            raise ValueError(f"unknown controller {controller!r}; valid: {', '.join(CONTROLLERS)}")
        for name in parameters:
            setting = PARAMETERS[name]
            for value in values[name]:
                for seed in seeds:
                    kind = () if controller == "abcf" else ("--controller", controller)
                    args = (*kind, "--seed", str(int(seed)),
                            *setting.arguments(controller, value), *extra)
                    jobs.append(Job(controller, name, float(value), int(seed), args,
                                    job_key(args, code, versions)))
    return jobs


@dataclass(frozen=True)
class Outcome:
    """What one tuning run gave.

    Attributes
    ----------
    status : str
        ``"ok"``, ``"no finite cost"`` or ``"failed"``.
    reduction : dict of str to float
        ISE reduction over passive of each controlled point [%]; empty
        unless ``ok``.
    objective : float
        Reduction of the mean normalised ISE (the tuning objective) [%];
        NaN unless ``ok``.
    error : str
        Why a run failed (its last line of standard error).
    """

    status: str
    reduction: dict[str, float] = field(default_factory=dict)
    objective: float = math.nan
    error: str = ""


def read_outcome(folder: Path) -> Outcome | None:
    """The outcome of a finished job folder, or None when it holds no finished run.

    Parameters
    ----------
    folder : Path
        A job folder.

    Returns
    -------
    Outcome or None
        From its ``abc_result.json``: the ISE reductions [%], or the
        run's status and message when it found no result.
    """
    import json

    from tuning.results import read_lqr_result, read_result

    path = folder / "abc_result.json"
    if not path.is_file():
        return None
    try:
        lqr = json.loads(path.read_text(encoding="utf-8")).get("controller") == "lqr"
        data = (read_lqr_result(path) if lqr else read_result(path)).data
    except (OSError, ValueError, AttributeError):
        return None   # not a finished, complete result set: run (or resume) the job
    if data.get("status", "ok") != "ok":
        return Outcome(str(data.get("status")), error=str(data.get("message", "")))
    passive, tuned = data["passive_ise"], data["tuned_ise"]
    ratio = {k: float(tuned[k]) / float(passive[k]) for k in passive}
    return Outcome("ok", {k: 100.0 * (1.0 - r) for k, r in ratio.items()},
                   100.0 * (1.0 - float(np.mean(list(ratio.values())))))


def environment() -> dict[str, str]:
    """This process's environment with the repository first on ``PYTHONPATH``.

    Returns
    -------
    dict of str to str
        The environment of a job's process.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(_ROOT), *filter(None, [env.get("PYTHONPATH")])])
    return env


def job_command(job: Job, resume: bool, kernel: str = "auto") -> list[str]:
    """The ``tuning.abc`` command of ``job``, run in the folder holding its job folder.

    ``--out`` is the job's key, relative, so that the command a run records
    is the same wherever it runs (here or on a Dask worker); ``--kernel``
    is not part of the key (every kernel gives the same results to the last bit).

    Parameters
    ----------
    job : Job
        The tuning run.
    resume : bool
        Add ``--resume`` (continue from the job folder's checkpoint).
    kernel : str
        ``--kernel`` of the run.

    Returns
    -------
    list of str
        The command, ``sys.executable`` first.
    """
    return [sys.executable, "-m", "tuning.abc", *job.arguments, "--workers", "1",
            "--no-pdf", "--quiet", "--kernel", str(kernel), "--out", job.key,
            *(("--resume",) if resume else ())]


def job_outcome(folder: Path, returncode: int, stderr: str) -> Outcome:
    """The outcome of a job whose process ended with ``returncode`` and ``stderr``.

    Parameters
    ----------
    folder : Path
        The job folder.
    returncode : int
        The process's exit code.
    stderr : str
        Its standard error.

    Returns
    -------
    Outcome
        The folder's outcome (:func:`read_outcome`) after exit code 0 or
        :data:`EXIT_NO_FINITE_COST`; otherwise ``"failed"`` with the last line of
        ``stderr`` (or the exit code).
    """
    if returncode in (0, EXIT_NO_FINITE_COST):
        got = read_outcome(folder)
        if got is not None:
            return got
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    return Outcome("failed", error=(lines[-1] if lines else f"exit code {returncode}"))


@dataclass(frozen=True)
class Summary:
    """The study's numbers: for each parameter, value and controller, the
    spread over seeds of the objective's and each point's ISE reduction.

    Attributes
    ----------
    rows : list of dict
        One per (parameter, value, controller): ``parameter``, ``value``,
        ``controller``, ``seeds``, ``failed`` (seeds without a result, and
        why), and for ``objective`` and each point ``mean``, ``std``,
        ``min``, ``max`` [%].
    verdicts : list of dict
        One per (parameter, value) with both controllers: ``winner``
        (``"abcf"``, ``"lqr"`` or ``"tie"``: the means differ by less than
        the larger standard deviation) and ``difference`` (ABCF minus LQR,
        percentage points).
    """

    rows: list[dict[str, Any]]
    verdicts: list[dict[str, Any]]


def _spread(values: Sequence[float]) -> dict[str, float]:
    a = np.asarray([v for v in values if math.isfinite(v)], float)
    if a.size == 0:
        return {"mean": math.nan, "std": math.nan, "min": math.nan, "max": math.nan}
    return {"mean": float(a.mean()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "min": float(a.min()), "max": float(a.max())}


def summarise(jobs: Sequence[Job], outcomes: Mapping[str, Outcome]) -> Summary:
    """Group the outcomes by (parameter, value, controller) over the seeds.

    Parameters
    ----------
    jobs : sequence of Job
        Every job of the study.
    outcomes : mapping of str to Outcome
        Outcome by job key.

    Returns
    -------
    Summary
        The rows and verdicts.
    """
    groups: dict[tuple[str, float, str], list[Job]] = {}
    for job in jobs:
        groups.setdefault((job.parameter, job.value, job.controller), []).append(job)
    rows = []
    for (parameter, value, controller), members in groups.items():
        got = [outcomes[j.key] for j in members]
        ok = [o for o in got if o.status == "ok"]
        points = sorted({p for o in ok for p in o.reduction})
        row: dict[str, Any] = {
            "parameter": parameter, "value": value, "controller": controller,
            "seeds": [j.seed for j in members],
            "failed": {str(j.seed): (o.error or o.status) for j, o in zip(members, got)
                       if o.status != "ok"},
            "objective": _spread([o.objective for o in ok])}
        row.update({p: _spread([o.reduction[p] for o in ok]) for p in points})
        rows.append(row)
    verdicts = []
    by_point = {(r["parameter"], r["value"], r["controller"]): r for r in rows}
    for (parameter, value, controller), row in by_point.items():
        other = by_point.get((parameter, value, "lqr"))
        if controller != "abcf" or other is None:
            continue
        a, b = row["objective"], other["objective"]
        diff = a["mean"] - b["mean"]
        if not math.isfinite(diff):
            winner = "none"
        elif abs(diff) < max(a["std"], b["std"]):
            winner = "tie"
        else:
            winner = "abcf" if diff > 0 else "lqr"
        verdicts.append({"parameter": parameter, "value": value, "winner": winner,
                         "difference": diff})
    return Summary(rows, verdicts)
