"""Every public function and class documents itself in numpydoc, with units.

In the manner of python-control's ``control/tests/docstrings_test.py``. The rules, for every
public module of a package in :data:`PACKAGES` (no path component starting with ``_``) and
every function or class it defines whose name does not start with ``_``, and for every public
method (and property) a public class defines:

1. there is a docstring;
2. a ``Parameters`` section names every parameter but ``self`` and ``cls``
   (``*args`` and ``**kwargs`` as ``*args``/``args`` and ``**kwargs``/``kwargs``; a class's
   constructor parameters may be listed under ``Parameters`` or ``Attributes``; several names
   may share an entry, ``a, b : float``);
3. each entry of ``Parameters`` has a description line under its ``name : type`` line;
4. a function or method that returns something (an annotation other than ``None``) has a
   ``Returns`` or ``Yields`` section; properties are exempt, their summary says what they are;
5. a parameter named in :data:`UNIT_PARAMETERS` shows its unit in its entry, in brackets
   (``[s]``, ``[m/s]``, ``[-]``) or in words (``seconds``, ``metres``...), unless its type
   says it is no quantity (``step : casadi.Function``).
"""

from __future__ import annotations

import importlib
import inspect
import re
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

PACKAGES = ("model", "fuzzy", "tuning", "analysis")
"""The packages held to these rules."""
PACKAGES_TO_ADD = ()
"""The packages that join :data:`PACKAGES` once their docstrings pass."""

UNIT_PARAMETERS = frozenset({
    # time, frequency, length and speed
    "t", "dt", "h", "step", "duration", "time", "settle_time", "sample_time", "timeout",
    "age_s", "frequency", "amplitude", "height", "length", "wheelbase", "speed",
    # forces and torques
    "force", "force_bound", "torque", "torque_x", "torque_y", "T_x", "T_y", "F_d", "F_h",
    "F_dyn", "F_down", "preload", "mu",
    # the vehicle (the paper's symbols)
    "M_s", "M_us", "J_x", "J_y", "k_s", "c_s", "k_t", "c_t", "l1", "l2", "l_s", "b", "b_s",
    "g", "deflection", "travel_bump", "travel_rebound", "k_stop", "c_stop", "e_p", "e_d",
    # the hydraulics
    "A_p", "P_L", "P_s", "Q_r", "x_v", "x_v_max", "x_cmd", "beta", "sigma", "gamma", "tau_F",
    "tau_v", "relief_gain", "gain_e", "gain_de", "valve_gain",
})
"""Parameters that are physical quantities wherever they appear in :data:`PACKAGES`: their
entry must show a unit."""

_UNIT = re.compile(
    r"\[[^\]]+\]|\b(seconds?|metres?|meters?|hertz|Hz|newtons?|pascals?|radians?|"
    r"dimensionless|per second|m/s|rad/s|N m|N|Pa|MPa|kg)\b")
_NOT_A_NUMBER = re.compile(r"Function|Stepper|\bstr\b|\bbool\b")
"""Types of a parameter that, named as a quantity (``step``), is not one."""
_SECTION = re.compile(r"^([A-Z][A-Za-z ]+)\n-{3,}\s*$", re.M)


def _modules(package: str) -> list[str]:
    """The public modules of a package (no ``__init__``, no part starting with ``_``)."""
    out = []
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        if parts[-1] == "__init__":
            continue
        if any(p.startswith("_") for p in parts):
            continue
        out.append(".".join(parts))
    return out


def sections(doc: str) -> dict[str, str]:
    """The numpydoc sections of a docstring, by heading."""
    heads = list(_SECTION.finditer(doc))
    return {m.group(1).strip(): doc[m.end():heads[i + 1].start() if i + 1 < len(heads) else None]
            for i, m in enumerate(heads)}


def entries(section: str) -> dict[str, tuple[str, str]]:
    """The entries of a Parameters-like section: each name, its type and its description.

    An entry is a ``name : type`` (or bare ``name``) line at the section's indentation,
    followed by its more indented description; ``a, b : float`` names two parameters and
    ``*args`` is read as ``args``.
    """
    lines = [line for line in section.splitlines() if line.strip()]
    indent = min((len(line) - len(line.lstrip()) for line in lines), default=0)
    out: dict[str, tuple[str, str]] = {}
    names: list[str] = []
    kind, body = "", []
    for line in lines + [" " * indent + "end"]:
        if len(line) - len(line.lstrip()) > indent:
            body.append(line.strip())
            continue
        for name in names:
            out[name] = (kind, " ".join(body))
        head, _, kind = line.strip().partition(" : ")
        names, body = [n.strip().lstrip("*") for n in head.split(",")], []
    return out


def _returns_something(func) -> bool:
    try:
        ann = inspect.signature(func).return_annotation
    except (TypeError, ValueError):
        return False
    if ann is inspect.Signature.empty:
        return False
    return ann not in (None, "None", "NoReturn", "Never", type(None))


def _parameters(func, *, skip_first: bool) -> list[str]:
    try:
        params = list(inspect.signature(func).parameters.values())
    except (TypeError, ValueError):
        return []
    if skip_first and params and params[0].name in ("self", "cls"):
        params = params[1:]
    return [p.name for p in params if p.name not in ("self", "cls")]


def _check_callable(where: str, func, doc: str, *, skip_first: bool,
                    constructor=None) -> list[str]:
    """What ``doc``, the docstring of ``func`` (a class when ``constructor`` is given),
    breaks of the rules."""
    problems = []
    if not doc.strip():
        return [f"{where}: no docstring"]
    parts = sections(doc)
    documented = {}
    for heading in ("Parameters", "Other Parameters") + (("Attributes",) if constructor else ()):
        if heading in parts:
            documented.update(entries(parts[heading]))
    target = constructor if constructor is not None else func
    params = _parameters(target, skip_first=skip_first)
    missing = [p for p in params if p not in documented]
    if missing:
        problems.append(f"{where}: parameters not documented: {missing}")
    for name in params:
        if name not in documented:
            continue
        kind, text = documented[name]
        if not text:
            problems.append(f"{where}: parameter {name!r} has no description")
        elif name in UNIT_PARAMETERS and not _NOT_A_NUMBER.search(kind) and not _UNIT.search(text):
            problems.append(f"{where}: parameter {name!r} shows no unit")
    if constructor is None and _returns_something(func) \
            and not ({"Returns", "Yields"} & parts.keys()):
        problems.append(f"{where}: returns a value but has no Returns section")
    return problems


@cache
def _problems(module: str) -> tuple[str, ...]:
    """Every rule broken in a module, one line each."""
    mod = importlib.import_module(module)
    problems = []
    for name, obj in vars(mod).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module:
            continue
        where = f"{module}.{name}"
        if inspect.isfunction(inspect.unwrap(obj)) and not inspect.isclass(obj):
            problems += _check_callable(where, obj, inspect.getdoc(obj) or "", skip_first=False)
        elif inspect.isclass(obj):
            doc = obj.__doc__ or ""
            init = obj.__dict__.get("__init__")  # a dataclass's own, generated one included
            if inspect.isfunction(init):
                problems += _check_callable(where, obj, inspect.cleandoc(doc), skip_first=True,
                                            constructor=init)
            elif not doc.strip():
                problems.append(f"{where}: no docstring")
            for attr, member in obj.__dict__.items():
                if attr.startswith("_"):
                    continue
                mwhere = f"{where}.{attr}"
                if isinstance(member, property):
                    if not (member.__doc__ or "").strip():
                        problems.append(f"{mwhere}: no docstring")
                    continue
                if isinstance(member, (staticmethod, classmethod)):
                    func, skip = member.__func__, isinstance(member, classmethod)
                elif inspect.isfunction(member):
                    func, skip = member, True
                else:
                    continue
                problems += _check_callable(mwhere, func, inspect.getdoc(func) or "",
                                            skip_first=skip)
    return tuple(problems)


@pytest.mark.parametrize("package", PACKAGES)
def test_every_public_function_and_class_has_a_numpydoc_docstring(package):
    problems = [p for module in _modules(package) for p in _problems(module)]
    assert not problems, f"{len(problems)} docstring problems:\n" + "\n".join(problems)


def test_the_section_parser():
    doc = inspect.cleandoc("""Summary.

        Parameters
        ----------
        a, b : float
            Lengths [m].
        *args : float
            More.
        c : int

        Returns
        -------
        float
        """)
    parts = sections(doc)
    assert set(parts) == {"Parameters", "Returns"}
    assert entries(parts["Parameters"]) == {"a": ("float", "Lengths [m]."),
                                            "b": ("float", "Lengths [m]."),
                                            "args": ("float", "More."), "c": ("int", "")}
    assert _UNIT.search("Lengths [m].") and not _UNIT.search("How many.")


def test_the_rules_catch_what_they_promise():
    def bad(dt: float, step, name: str, flag: bool = False) -> float:
        """Summary.

        Parameters
        ----------
        dt : float
            The step.
        step : casadi.Function
        flag : bool
            A switch.
        """

    def good(dt: float, *args: float, **kwargs: float) -> None:
        """Summary.

        Parameters
        ----------
        dt : float
            The step [s].
        *args, **kwargs : float
            More.
        """

    problems = _check_callable("bad", bad, inspect.getdoc(bad), skip_first=False)
    assert problems == ["bad: parameters not documented: ['name']",
                        "bad: parameter 'dt' shows no unit",
                        "bad: parameter 'step' has no description",
                        "bad: returns a value but has no Returns section"]
    assert not _check_callable("good", good, inspect.getdoc(good), skip_first=False)
