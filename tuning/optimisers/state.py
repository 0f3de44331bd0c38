"""The state of the ABC optimiser (:class:`tuning.optimisers.colony.ABCSolver`).

:class:`ABCState` is the complete, resumable state of a run after a cycle
(generator included) with a plain-JSON form (``to_dict`` / ``from_dict``); a run's
result (:class:`tuning.optimisers.result.OptimiserResult`) carries its final one. In JSON,
+inf (a rejected candidate's cost, or the limit of a run without scouts) is the string
``"inf"``, the project's one encoding (:func:`model.workbench.files.jsonable`); states written with ``None``
for +inf, as earlier versions did, are still read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
from numpy.typing import NDArray

__all__ = ["ABCState", "STATE_FORMAT", "INF_TEXT", "readonly_copy", "plain_copy"]

STATE_FORMAT = "abc-state/1"
"""Tag written into :meth:`ABCState.to_dict`; :meth:`ABCState.from_dict` checks it."""


# --------------------------------------------------------------------------
# JSON helpers: +inf <-> "inf"
# --------------------------------------------------------------------------
INF_TEXT = "inf"
"""How +inf is written in JSON, the project's one encoding (as :func:`model.workbench.files.jsonable`)."""


def _enc(a: NDArray[Any]) -> Any:
    """Nested lists; +inf (the only non-finite value ever stored) becomes ``"inf"``."""
    if a.dtype.kind in "iu":
        return a.tolist()
    obj = a.astype(object)
    obj[~np.isfinite(a)] = INF_TEXT
    return obj.tolist()


def _dec(x: Any, dtype: type = float) -> NDArray[Any]:
    """Inverse of :func:`_enc`: ``"inf"`` (and ``None``, as earlier states wrote it) become +inf."""
    if dtype is float:
        return np.array(_to_inf(x), dtype=float)
    return np.array(x, dtype=dtype)


def _to_inf(x: Any) -> Any:
    if isinstance(x, list):
        return [_to_inf(v) for v in x]
    return math.inf if x is None or x == INF_TEXT else x


def _enc_limit(limit: float) -> Any:
    return INF_TEXT if math.isinf(limit) else limit


def _dec_limit(limit: Any) -> float:
    return math.inf if limit is None or limit == INF_TEXT else limit


def readonly_copy(a: NDArray[Any]) -> NDArray[Any]:
    """A read-only copy of an array (a state is a snapshot, never a view).

    Parameters
    ----------
    a : ndarray
        The array.

    Returns
    -------
    ndarray
        A copy with ``writeable`` False.
    """
    a = np.array(a, copy=True)
    a.flags.writeable = False
    return a


# --------------------------------------------------------------------------
# state and result
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class ABCState:
    """Complete state of an ABC run after a cycle (or after initialisation).

    The arrays always carry the colony axis first, also for a single colony.
    They are read-only copies: the state is a snapshot, never a view into a
    running optimiser.

    Attributes
    ----------
    population : ndarray, shape (K, FS, D)
        Food sources.
    costs : ndarray, shape (K, FS)
        Their costs (non-finite costs stored as +inf).
    trials : ndarray of int, shape (K, FS)
        Abandonment counters.
    best_x : ndarray, shape (K, D)
        Best point found so far, per colony.
    best_f : ndarray, shape (K,)
        Its cost.
    cycle : int
        Number of completed cycles (0 after initialisation).
    nfev : int
        Objective evaluations so far: sets of K candidates, one per colony,
        each set counted once however it was batched.
    n_calls : int
        Python calls of the objective (differs from ``nfev`` when vectorised).
    n_evaluations : ndarray of int, shape (K,)
        Evaluations each colony has used (its own scouts only).
    n_scouts : ndarray of int, shape (K,)
        Scouts sent so far, per colony.
    n_nonfinite : ndarray of int, shape (K,)
        Non-finite costs received so far, per colony.
    history : ndarray, shape (cycle + 1, K)
        Best cost after initialisation and after each cycle.
    rng_state : dict
        ``rng.bit_generator.state`` of the run's generator.
    config : dict
        Settings the state belongs to (``n_food``, ``n_colonies``, ``dim``,
        ``lower``, ``upper``, ``limit``, ``onlooker``, ``update``, ``fitness``);
        a resumed run must use the same ones.
    """

    population: NDArray[np.float64]
    costs: NDArray[np.float64]
    trials: NDArray[np.int64]
    best_x: NDArray[np.float64]
    best_f: NDArray[np.float64]
    cycle: int
    nfev: int
    n_calls: int
    n_evaluations: NDArray[np.int64]
    n_scouts: NDArray[np.int64]
    n_nonfinite: NDArray[np.int64]
    history: NDArray[np.float64]
    rng_state: Mapping[str, Any]
    config: Mapping[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON form: nested lists, floats, ints and strings.

        Non-finite costs are stored as +inf and encoded as the string
        ``"inf"``, as everywhere in the project's JSON; the limit ``inf``
        (scouts disabled) likewise.  :meth:`from_dict` also reads ``None``
        for +inf, the encoding of earlier checkpoints.  Floats pass
        through ``json`` exactly (shortest round-trip repr), so
        ``ABCState.from_dict(json.loads(json.dumps(s.to_dict())))`` restores
        ``s`` bit for bit.  The generator's state keeps Python ints (128-bit for
        PCG64), which ``json`` round-trips exactly.

        Returns
        -------
        dict
            The state as JSON values.
        """
        cfg = dict(self.config)
        cfg["lower"] = _enc(np.asarray(cfg["lower"]))
        cfg["upper"] = _enc(np.asarray(cfg["upper"]))
        cfg["limit"] = _enc_limit(cfg["limit"])
        return {
            "format": STATE_FORMAT,
            "population": _enc(self.population),
            "costs": _enc(self.costs),
            "trials": _enc(self.trials),
            "best_x": _enc(self.best_x),
            "best_f": _enc(self.best_f),
            "cycle": int(self.cycle),
            "nfev": int(self.nfev),
            "n_calls": int(self.n_calls),
            "n_evaluations": _enc(self.n_evaluations),
            "n_scouts": _enc(self.n_scouts),
            "n_nonfinite": _enc(self.n_nonfinite),
            "history": _enc(self.history),
            "rng_state": plain_copy(self.rng_state),
            "config": cfg,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "ABCState":
        """Inverse of :meth:`to_dict`.

        Parameters
        ----------
        data : mapping
            What :meth:`to_dict` returned (or its JSON round trip).

        Returns
        -------
        ABCState
            The state.

        Raises
        ------
        ValueError
            If ``data`` is not a state of this format or its arrays do not fit
            together.
        """
        if not isinstance(data, Mapping):
            raise ValueError(f"not an ABC state: expected a mapping, got {type(data).__name__}")
        if data.get("format") != STATE_FORMAT:
            raise ValueError(
                f"not an ABC state: format must be {STATE_FORMAT!r}, got {data.get('format')!r}"
            )
        try:
            return cls._from_checked(data)
        except KeyError as exc:
            raise ValueError(f"not an ABC state: entry {exc} is missing") from None
        except (TypeError, AttributeError, OverflowError) as exc:
            raise ValueError(f"not an ABC state: an entry has the wrong type ({exc})") from None
        except ValueError as exc:
            raise ValueError(f"not an ABC state: {exc}") from None

    @classmethod
    def _from_checked(cls, data: Mapping[str, Any]) -> "ABCState":
        cfg = dict(data["config"])
        cfg["lower"] = readonly_copy(_dec(cfg["lower"]))
        cfg["upper"] = readonly_copy(_dec(cfg["upper"]))
        cfg["limit"] = _dec_limit(cfg["limit"])
        K, FS, D = int(cfg["n_colonies"]), int(cfg["n_food"]), int(cfg["dim"])
        cycle = int(data["cycle"])
        arrays = {
            "population": (_dec(data["population"]), (K, FS, D)),
            "costs": (_dec(data["costs"]), (K, FS)),
            "trials": (_dec(data["trials"], np.int64), (K, FS)),
            "best_x": (_dec(data["best_x"]), (K, D)),
            "best_f": (_dec(data["best_f"]), (K,)),
            "n_evaluations": (_dec(data["n_evaluations"], np.int64), (K,)),
            "n_scouts": (_dec(data["n_scouts"], np.int64), (K,)),
            "n_nonfinite": (_dec(data["n_nonfinite"], np.int64), (K,)),
            "history": (_dec(data["history"]).reshape(-1, K), (cycle + 1, K)),
        }
        for name, (arr, shape) in arrays.items():
            if arr.shape != shape:
                raise ValueError(f"state field {name!r} must have shape {shape}, got {arr.shape}")
        return cls(
            **{name: readonly_copy(arr) for name, (arr, _) in arrays.items()},
            cycle=cycle,
            nfev=int(data["nfev"]),
            n_calls=int(data["n_calls"]),
            rng_state=plain_copy(data["rng_state"]),
            config=cfg,
        )


def plain_copy(obj: Any) -> Any:
    """Deep copy of a generator state into dicts, lists, ints, floats, strings.

    Parameters
    ----------
    obj : object
        A generator state (``numpy.random.Generator.bit_generator.state``) or any nest of dicts,
        lists and scalars.

    Returns
    -------
    object
        The copy, of plain Python types.
    """
    if isinstance(obj, Mapping):
        return {str(k): plain_copy(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain_copy(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj
