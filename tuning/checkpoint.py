"""Checkpoints of a tuning run that cannot be silently wrong: fingerprinted, sealed, validated.

A checkpoint (``checkpoint.json`` in the run's ``--out``) holds the complete
ABC state after a cycle, so ``--resume`` continues a killed or interrupted
run to the same result bit for bit. Three things guard it:

* the **fingerprint** of the run (:func:`tuning.fingerprint.run_fingerprint`):
  every tuning and closed-loop setting, every vehicle parameter, the training
  road (length, step and a digest of its samples), a digest of the compiled
  closed loop (the CasADi function's serialisation: the code that computes
  the costs) and the CasADi and NumPy versions. A resume whose fingerprint
  differs is refused with the first setting that differs named
  (:func:`tuning.fingerprint.fingerprint_difference`, :class:`CheckpointRefused`);
* a **content digest** (:func:`model.workbench.outputs.seal`): a hand-edited or damaged
  file is refused;
* **validation** on load (:func:`read_checkpoint`): structure, shapes,
  counts, finite values, bounds and the generator's name and state; messages
  name the file and the entry.

Which file a run writes (:func:`plan_checkpoint`): a new run writes
``checkpoint.json`` only into a folder that has none; otherwise it writes
``checkpoint-<run id>.json`` (the run id is the start of the fingerprint's
digest), so neither a finished nor an interrupted earlier run loses its
checkpoint. Once the new run's result set is complete, its checkpoint
replaces ``checkpoint.json`` (:func:`promote_checkpoint`). ``--resume``
takes, of ``checkpoint-<run id>.json`` and ``checkpoint.json``, those made
with the same fingerprint (the further one if both are).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from model.workbench.files import jsonable, write_json
from model.workbench.reading import parse_json, read_file_bytes
from model.workbench.outputs import seal, unseal

from tuning.fingerprint import fingerprint_difference, run_id
from tuning.optimisers.state import ABCState, STATE_FORMAT

__all__ = ["CHECKPOINT_NAME", "CHECKPOINT_FORMAT", "Checkpoint", "write_checkpoint",
           "read_checkpoint", "plan_checkpoint", "promote_checkpoint", "read_limited",
           "read_checkpoint_json", "MAX_CHECKPOINT_BYTES", "CheckpointRefused"]

CHECKPOINT_NAME = "checkpoint.json"
"""File name of the checkpoint of the folder's latest finished (or first) run."""
CHECKPOINT_FORMAT = "abcf-suspension/abc_checkpoint/2"
"""Tag of the checkpoint layout (version 2: fingerprinted and sealed)."""
MAX_CHECKPOINT_BYTES = 256 * 1024 ** 2
"""Largest checkpoint read (256 MiB; one of 10 000 cycles of 10 000 food sources is ~30 MB)."""
_BIT_GENERATOR = "PCG64"
"""The bit generator of :func:`numpy.random.default_rng`, the only one a run uses."""
_COUNTS = ("simulations", "rejected", "diverged", "overpressure")


class CheckpointRefused(ValueError):
    """A checkpoint of another run, refused for a resume.

    Parameters
    ----------
    difference : str
        The first setting that differs (:func:`tuning.fingerprint.fingerprint_difference`), e.g.
        ``"seed is 1 here but 0 in the checkpoint"``.
    path : path
        The checkpoint file.
    """

    def __init__(self, difference: str, path: str | Path) -> None:
        self.difference, self.path = difference, Path(path)
        super().__init__(f"resume refused: {difference} ({self.path}); rerun with the same "
                         "settings or without resuming")

    def __reduce__(self) -> tuple:  # picklable from a worker process
        return (type(self), (self.difference, self.path))


# --------------------------------------------------------------------------
# writing and reading
# --------------------------------------------------------------------------
def read_limited(path: Path, limit: int, what: str) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes, or a one-line ValueError.

    :func:`model.workbench.reading.read_file_bytes`: a folder, a device, a FIFO
    (which would block), a link loop or a larger file is refused before
    reading; a missing file is "no <what> at <path>".

    Parameters
    ----------
    path : Path
        The file.
    limit : int
        Largest size read [bytes].
    what : str
        What the file is, for the messages (``checkpoint``).

    Returns
    -------
    bytes
        The file's content.
    """
    return read_file_bytes(path, what, limit, missing=f"no {what} at {path}")


def read_checkpoint_json(path: Path, limit: int | None = None) -> Any:
    """The parsed JSON of a checkpoint file of at most ``limit`` bytes (default
    :data:`MAX_CHECKPOINT_BYTES`; :func:`read_limited`), or a one-line ValueError.

    Parameters
    ----------
    path : Path
        The checkpoint file.
    limit : int, optional
        Largest size read [bytes].

    Returns
    -------
    object
        The parsed JSON document.
    """
    raw = read_limited(path, MAX_CHECKPOINT_BYTES if limit is None else limit, "checkpoint")
    return parse_json(raw, "checkpoint", path)


@dataclass(frozen=True)
class Checkpoint:
    """A checkpoint as read and validated.

    Attributes
    ----------
    path : Path
        The file it was read from.
    fingerprint : dict
        :func:`tuning.fingerprint.run_fingerprint` of the run that wrote it.
    state : ABCState
        The colony state at the end of the last completed cycle.
    objective : dict
        The objective's counters and cooperative-mode bests.
    best_per_cycle : list of ndarray, shape (5, 7) each
        (an LQR run's: its best decision vector, log10 weights, each)
    elapsed : float
        Wall time [s] of the processes that ran it so far.
    processes : int
        Number of processes that ran it so far.
    """

    path: Path
    fingerprint: dict
    state: ABCState
    objective: dict
    best_per_cycle: list
    elapsed: float
    processes: int


def write_checkpoint(path: str | Path, fingerprint: Mapping[str, Any], state: ABCState,
                     objective: Mapping[str, Any], best_per_cycle: list,
                     elapsed: float, processes: int) -> Path:
    """Write a sealed checkpoint atomically; returns the path.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    fingerprint : mapping
        The run's :func:`tuning.fingerprint.run_fingerprint`.
    state : ABCState
        The colony state at the end of a cycle.
    objective : mapping
        The objective's counters and cooperative-mode bests.
    best_per_cycle : list of ndarray
        The best centres (shape (5, 7) [N]) or, for an LQR run, the best decision vector, after each
        cycle.
    elapsed : float
        Wall time [s] of the processes that ran the run so far.
    processes : int
        Number of processes that ran the run so far.

    Returns
    -------
    Path
        ``path``.
    """
    doc = jsonable({"format": CHECKPOINT_FORMAT, "run": dict(fingerprint),
                    "abc_state": state.to_dict(), "objective": dict(objective),
                    "best_per_cycle": [np.asarray(b).tolist() for b in best_per_cycle],
                    "elapsed": float(elapsed), "processes": int(processes)})
    return write_json(path, seal(doc))


class _Bad(ValueError):
    pass


def _need(cond: bool, where: str, what: str) -> None:
    if not cond:
        raise _Bad(f"{where} {what}")


def _int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _array(data: Mapping[str, Any], key: str, where: str, shape: tuple, *, kind: str = "float",
           lo: float | None = None, hi: float | None = None, inf_ok: bool = False) -> np.ndarray:
    """An array entry of the checkpoint, checked: shape, type, finite, range."""
    name = f"{where}.{key}"
    _need(key in data, name, "is missing")

    def leaf(v: Any) -> float:
        if inf_ok and (v == "inf" or v is None):
            return math.inf
        if kind == "int":
            _need(_int(v), name, f"must hold integers, got {v!r}")
        else:
            _need(_num(v), name, f"must hold numbers, got {v!r}")
        return float(v)

    def walk(x: Any, depth: int) -> Any:
        if depth == len(shape):
            return leaf(x)
        _need(isinstance(x, list) and len(x) == shape[depth], name,
              f"must have shape {shape}")
        return [walk(e, depth + 1) for e in x]

    arr = np.array(walk(data[key], 0), dtype=float).reshape(shape)
    finite = np.isfinite(arr)
    bad = ~finite & ~(np.isposinf(arr) if inf_ok else False)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise _Bad(f"{name}{list(idx)} is {arr[idx]}, not a finite number")
    for limit, op, word in ((lo, np.less, "below"), (hi, np.greater, "above")):
        if limit is not None:
            out = op(arr, limit) & finite
            if out.any():
                idx = tuple(int(i) for i in np.argwhere(out)[0])
                raise _Bad(f"{name}{list(idx)} = {float(arr[idx])!r} is {word} "
                           f"{float(limit)!r}, outside the run's bounds")
    return arr


def _check_rng(rng: Any, where: str) -> None:
    _need(isinstance(rng, dict), where, "must be an object")
    _need(rng.get("bit_generator") == _BIT_GENERATOR, f"{where}.bit_generator",
          f"must be {_BIT_GENERATOR!r} (the generator of numpy.random.default_rng), "
          f"got {rng.get('bit_generator')!r}")
    inner = rng.get("state")
    _need(isinstance(inner, dict) and set(inner) == {"state", "inc"}, f"{where}.state",
          "must be an object with 'state' and 'inc'")
    for k in ("state", "inc"):
        v = inner[k]
        _need(_int(v) and 0 <= v < 2 ** 128, f"{where}.state.{k}",
              f"must be an integer in [0, 2**128), got {v!r}")
    _need(inner["inc"] % 2 == 1, f"{where}.state.inc", "must be odd (a PCG64 increment)")
    _need(rng.get("has_uint32") in (0, 1), f"{where}.has_uint32", "must be 0 or 1")
    u = rng.get("uinteger")
    _need(_int(u) and 0 <= u < 2 ** 32, f"{where}.uinteger",
          f"must be an integer in [0, 2**32), got {u!r}")
    known = {"bit_generator", "state", "has_uint32", "uinteger"}
    _need(set(rng) == known, where, f"must have exactly the entries {sorted(known)}")


def _validate(doc: dict, fingerprint: Mapping[str, Any] | None, max_cycles: int | None) -> tuple:
    _need(doc.get("format") == CHECKPOINT_FORMAT, "format",
          f"must be {CHECKPOINT_FORMAT!r}, got {doc.get('format')!r} (a checkpoint of an "
          f"earlier version or another program)")
    for key, typ in (("run", dict), ("abc_state", dict), ("objective", dict),
                     ("best_per_cycle", list)):
        _need(key in doc, key, "is missing")
        _need(isinstance(doc[key], typ), key, f"must be {'an object' if typ is dict else 'a list'}"
              f", got {type(doc[key]).__name__}")
    st = doc["abc_state"]
    _need(st.get("format") == STATE_FORMAT, "abc_state.format", f"must be {STATE_FORMAT!r}")
    cfg = st.get("config")
    _need(isinstance(cfg, dict), "abc_state.config", "must be an object")
    for k in ("n_colonies", "n_food", "dim"):
        _need(_int(cfg.get(k)) and cfg[k] >= 1, f"abc_state.config.{k}",
              f"must be a positive integer, got {cfg.get(k)!r}")
    K, FS, D = cfg["n_colonies"], cfg["n_food"], cfg["dim"]
    cyc = st.get("cycle")
    _need(_int(cyc) and cyc >= 0, "abc_state.cycle", f"must be a non-negative integer, got {cyc!r}")
    if max_cycles is not None:
        _need(cyc <= max_cycles, "abc_state.cycle",
              f"= {cyc} exceeds the run's {max_cycles} cycles")
    lower = _array(cfg, "lower", "abc_state.config", (K, D))
    upper = _array(cfg, "upper", "abc_state.config", (K, D))
    _need(bool(np.all(lower < upper)), "abc_state.config", "bounds need lower < upper")
    run_settings = doc["run"].get("settings") if isinstance(doc["run"], dict) else None
    lqr = isinstance(run_settings, dict) and run_settings.get("controller") == "lqr"
    if fingerprint is not None:
        if lqr:  # per-weight bounds of log10 values (tuning.lqr_loop)
            rows = np.array([r[1:] for r in fingerprint["settings"]["lqr"]["log_bounds"]], float)
            _need(lower.shape == (1, len(rows)) and bool(np.all(lower[0] == rows[:, 0])
                                                         and np.all(upper[0] == rows[:, 1])),
                  "abc_state.config", "bounds differ from the run's LQR weight bounds")
        else:
            lo, hi = fingerprint["settings"]["bounds"]
            _need(bool(np.all(lower == lo) and np.all(upper == hi)), "abc_state.config",
                  f"bounds differ from the run's {lo} .. {hi} N")
    lo_, hi_ = float(lower.min()), float(upper.max())
    pop = _array(st, "population", "abc_state", (K, FS, D), lo=lo_, hi=hi_)
    if np.any(pop < lower[:, None, :]) or np.any(pop > upper[:, None, :]):
        raise _Bad("abc_state.population is outside the run's bounds")
    costs = _array(st, "costs", "abc_state", (K, FS), lo=0.0, inf_ok=True)
    _array(st, "trials", "abc_state", (K, FS), kind="int", lo=0)
    best_x = _array(st, "best_x", "abc_state", (K, D), lo=lo_, hi=hi_)
    if np.any(best_x < lower) or np.any(best_x > upper):
        raise _Bad("abc_state.best_x is outside the run's bounds")
    best_f = _array(st, "best_f", "abc_state", (K,), lo=0.0, inf_ok=True)
    _need(bool(np.all(best_f <= costs.min(axis=1))), "abc_state.best_f",
          "is worse than a cost of the population (best so far must be the lowest)")
    hist = _array(st, "history", "abc_state", (cyc + 1, K), lo=0.0, inf_ok=True)
    _need(bool(np.all(hist[1:] <= hist[:-1])), "abc_state.history",
          "must never increase (best so far)")
    _need(bool(np.array_equal(hist[-1], best_f)), "abc_state.history",
          "last row must equal best_f")
    n_scouts = _array(st, "n_scouts", "abc_state", (K,), kind="int", lo=0)
    n_eval = _array(st, "n_evaluations", "abc_state", (K,), kind="int", lo=0)
    _array(st, "n_nonfinite", "abc_state", (K,), kind="int", lo=0)
    expected = FS + 2 * FS * cyc + n_scouts
    _need(bool(np.array_equal(n_eval, expected)), "abc_state.n_evaluations",
          f"must be FS + 2 FS cycles + scouts = {expected.astype(int).tolist()}")
    for k in ("nfev", "n_calls"):
        _need(_int(st.get(k)) and st[k] >= 0, f"abc_state.{k}",
              f"must be a non-negative integer, got {st.get(k)!r}")
    _check_rng(st.get("rng_state"), "abc_state.rng_state")
    obj = doc["objective"]
    counts = obj.get("counts")
    _need(isinstance(counts, dict) and set(counts) == set(_COUNTS), "objective.counts",
          f"must have the entries {list(_COUNTS)}")
    for k in _COUNTS:
        _need(_int(counts[k]) and counts[k] >= 0, f"objective.counts.{k}",
              f"must be a non-negative integer, got {counts[k]!r}")
    _need(counts["rejected"] <= counts["simulations"], "objective.counts.rejected",
          "exceeds the simulations")
    _array(obj, "coop_best", "objective", (5, 7))
    coop_cost = obj.get("coop_cost")
    _need(isinstance(coop_cost, list), "objective.coop_cost", "must be a list")
    _array(obj, "coop_cost", "objective", (len(coop_cost),), lo=0.0, inf_ok=True)
    bpc = doc["best_per_cycle"]
    _need(len(bpc) == cyc + 1, "best_per_cycle", f"must have {cyc + 1} entries, got {len(bpc)}")
    if lqr:  # the best decision vector (log10 weights) of each cycle
        best = _array(doc, "best_per_cycle", "", (cyc + 1, D))
        outside = (best < lower[0]) | (best > upper[0])
    else:
        best = _array(doc, "best_per_cycle", "", (cyc + 1, 5, 7))
        outside = ((best < lo_) | (best > hi_)) & (best != 0.0)  # 0: a fixed c4
    if outside.any():
        idx = [int(i) for i in np.argwhere(outside)[0]]
        raise _Bad(f"best_per_cycle{idx} = {float(best[tuple(idx)])!r} is outside the run's "
                   f"bounds {lo_!r} .. {hi_!r}")
    el = doc.get("elapsed")
    _need(_num(el) and math.isfinite(el) and el >= 0, "elapsed",
          f"must be a non-negative number of seconds, got {el!r}")
    pr = doc.get("processes", 1)
    _need(_int(pr) and pr >= 1, "processes", f"must be a positive integer, got {pr!r}")
    try:
        state = ABCState.from_dict(st)
    except (KeyError, TypeError, ValueError) as exc:
        raise _Bad(f"abc_state: {exc}") from None
    return state, obj, list(best), float(el), int(pr)


def read_checkpoint(path: str | Path, fingerprint: Mapping[str, Any] | None = None,
                    max_cycles: int | None = None) -> Checkpoint:
    """Read, unseal and validate a checkpoint.

    Parameters
    ----------
    path : str or Path
        The checkpoint file.
    fingerprint : dict, optional
        The resuming run's :func:`tuning.fingerprint.run_fingerprint`: a checkpoint made with a
        different one is refused, naming the first setting that differs.
    max_cycles : int, optional
        The run's cycles; a checkpoint further on is refused.

    Returns
    -------
    Checkpoint
        The validated checkpoint.

    Raises
    ------
    ValueError
        One line naming the file (and the entry, or the setting that differs).
    """
    path = Path(path)
    data = read_checkpoint_json(path)
    if not isinstance(data, dict):
        raise ValueError(f"checkpoint {path}: expected a JSON object, got "
                         f"{'null' if data is None else type(data).__name__}")
    body = unseal(data, f"checkpoint {path}")
    try:
        if fingerprint is not None:
            run = body.get("run")
            if isinstance(run, dict):
                diff = fingerprint_difference(fingerprint, run)
                if diff is not None:
                    raise CheckpointRefused(diff, path)
        state, obj, best, elapsed, processes = _validate(body, fingerprint, max_cycles)
    except _Bad as exc:
        raise ValueError(f"checkpoint {path}: {str(exc).lstrip('.')}") from None
    return Checkpoint(path=path, fingerprint=body["run"], state=state, objective=obj,
                      best_per_cycle=best, elapsed=elapsed, processes=processes)


# --------------------------------------------------------------------------
# which file: a checkpoint per run, promoted once the run's set is complete
# --------------------------------------------------------------------------
def plan_checkpoint(folder: str | Path, fingerprint: Mapping[str, Any], resume: bool,
                    max_cycles: int | None = None) -> tuple[Checkpoint | None, Path]:
    """The checkpoint to resume from (or None) and the file this run writes.

    A new run writes ``checkpoint.json`` in a folder without one, else
    ``checkpoint-<run id>.json``. With ``resume``, of these two files those
    made with ``fingerprint`` are candidates and the one further on is taken
    (and then written); when none is, the error of this run's own file (it is
    damaged or edited), else of ``checkpoint.json`` (it names the first
    setting that differs), else "no checkpoint", is raised.

    Parameters
    ----------
    folder : str or Path
        The run's output folder.
    fingerprint : mapping
        The run's :func:`tuning.fingerprint.run_fingerprint`.
    resume : bool
        Whether the run continues from a checkpoint.
    max_cycles : int, optional
        The run's cycles; a checkpoint further on is refused.

    Returns
    -------
    resume_from : Checkpoint or None
        The checkpoint to continue from (None without ``resume``).
    path : Path
        The checkpoint file this run writes.

    Raises
    ------
    ValueError
    """
    folder = Path(folder)
    main = folder / CHECKPOINT_NAME
    side = folder / f"checkpoint-{run_id(fingerprint)}.json"
    if not resume:
        return None, (main if not (main.exists() or main.is_symlink()) else side)
    found: list[Checkpoint] = []
    errors: list[ValueError] = []
    for p in (side, main):
        if not (p.exists() or p.is_symlink()):
            continue
        try:
            found.append(read_checkpoint(p, fingerprint, max_cycles))
        except ValueError as exc:
            errors.append(exc)
    if not found:  # this run's own checkpoint's error first, else checkpoint.json's
        if errors:
            raise errors[0]
        raise ValueError(f"cannot resume: no checkpoint at {main}")
    ck = max(found, key=lambda c: c.state.cycle)
    return ck, ck.path


def promote_checkpoint(path: str | Path) -> Path:
    """Make a finished run's ``checkpoint-<run id>.json`` the folder's ``checkpoint.json``.

    Parameters
    ----------
    path : str or Path
        The run's checkpoint file.

    Returns
    -------
    Path
        The folder's ``checkpoint.json``, or ``path`` when it cannot be replaced.
    """
    path = Path(path)
    main = path.parent / CHECKPOINT_NAME
    if path != main and path.exists():
        try:
            os.replace(path, main)
        except OSError:  # checkpoint.json is a folder or cannot be replaced: keep this one
            return path
    return main
