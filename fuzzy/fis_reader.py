"""Reading MATLAB Fuzzy Logic Toolbox ``.fis`` files back as our controller, or refusing them.

:func:`read_fis` (:func:`parse_fis` of a file's text) takes a ``.fis`` file,
written by :func:`fuzzy.fis.fis_text` or edited in the toolbox, as one
controller (:class:`FisController`: centres, gains, settings) when it is our
controller: Mamdani, two inputs of seven evenly spaced sets (NB and PB
triangles or ``trapmf`` shoulders), one output of seven symmetric triangles
of one half-width, product implication, sum aggregation, centroid, and the
49 rules of Table 1. Anything else is refused in one line naming the file
and what differs; a file the toolbox computes differently somewhere (short
shoulders, triangular end sets, output sets its samples do not integrate
exactly) is read with a :class:`FisWarning`. docs/export.md gives the checks.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

from model.workbench.validation import MAX_ECHO, shorten

from fuzzy.fis import END_SETS, FIS_NUM_POINTS, fis_vector
from fuzzy.rules import N_SETS, RULE_TABLE, SET_NAMES
from fuzzy.settings import AND_OPS, FuzzySettings

__all__ = ["MAX_FIS_BYTES", "FisController", "FisWarning", "parse_fis", "read_fis"]

MAX_FIS_BYTES = 1024 ** 2
"""Largest ``.fis`` file read (1 MiB; ours are about 3 kB)."""
_RTOL = 1e-9  # relative tolerance of the structure checks on a read file
_HALF = (N_SETS - 1) // 2


class FisWarning(UserWarning):
    """A ``.fis`` file read as our controller, but the toolbox computes it differently somewhere."""


@dataclass(frozen=True)
class FisController:
    """One controller as read from a ``.fis`` file.

    Attributes
    ----------
    centres : tuple of float
        Output centres ``c1..c7`` [N], NB..PB.
    gain_e : float
        Error gain ``g_e`` [1/m] (PB's apex is at ``1/g_e``).
    gain_de : float
        Error-rate gain ``g_de`` [s/m].
    settings : FuzzySettings
        AND of the file; product implication; COG.
    name : str
        The file's ``Name``.
    output_range : tuple of float
        The file's output ``Range`` [N].
    output_half_width : float
        Common half-width of the output triangles [N].
    end_sets : str
        Shape of NB and PB in the file (``"trapmf"`` or ``"trimf"``).
    """

    centres: tuple[float, ...]
    gain_e: float
    gain_de: float
    settings: FuzzySettings
    name: str = "controller"
    output_range: tuple[float, float] = (-1.0, 1.0)
    output_half_width: float = 0.1
    end_sets: str = "trapmf"

    @property
    def gains(self) -> tuple[float, float]:
        """``(g_e [1/m], g_de [s/m])``."""
        return (self.gain_e, self.gain_de)


_MF_LINE = re.compile(r"^MF(\d+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]\s*$")
_RULE_LINE = re.compile(r"^([-\d\s]+),\s*([-\d\s]+)\(\s*([-+\d.eE]+)\s*\)\s*:\s*(\d+)\s*$")


def _fail(source: str, what: str) -> ValueError:
    """The error naming the file; what it quotes of the file is cut at ``2 * MAX_ECHO``."""
    return ValueError(f"{source}: {shorten(what, 2 * MAX_ECHO)}")


def _numbers(text: str, source: str, what: str) -> list[float]:
    try:
        return [float(t) for t in text.replace(",", " ").split()]
    except ValueError:
        raise _fail(source, f"{what} must be numbers, got [{text}]") from None


def _sections(text: str, source: str) -> dict[str, list[str]]:
    sections: dict[str, list[str]] = {}
    current: list[str] | None = None
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line[0] in "#%":
            continue
        if line.startswith("[") and line.endswith("]") and "=" not in line:
            key = line[1:-1].strip()
            if key in sections:
                raise _fail(source, f"section [{key}] appears twice")
            current = sections[key] = []
        elif current is None:
            raise _fail(source, f"line {line!r} before the first section")
        else:
            current.append(line)
    return sections


def _entries(lines: list[str], source: str, section: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for line in lines:
        if line.startswith("MF"):
            continue
        key, sep, value = line.partition("=")
        if not sep:
            raise _fail(source, f"[{section}]: expected KEY=VALUE, got {line!r}")
        out[key.strip()] = value.strip()
    return out


def _string(entries: dict[str, str], key: str, source: str, section: str) -> str:
    if key not in entries:
        raise _fail(source, f"[{section}] has no {key}")
    return entries[key].strip().strip("'\"")


def _integer(entries: dict[str, str], key: str, source: str, section: str) -> int:
    value = _string(entries, key, source, section)
    try:
        return int(float(value)) if float(value).is_integer() else int(value)
    except ValueError:
        raise _fail(source, f"[{section}] {key} must be an integer, got {value!r}") from None


def _mfs(lines: list[str], source: str, section: str) -> list[tuple[str, str, list[float]]]:
    mfs = []
    for line in lines:
        if not line.startswith("MF"):
            continue
        m = _MF_LINE.match(line)
        if not m:
            raise _fail(source, f"[{section}]: cannot read membership function {line!r}")
        if int(m.group(1)) != len(mfs) + 1:
            raise _fail(source, f"[{section}]: MF{m.group(1)} out of order")
        mfs.append((m.group(2), m.group(3), _numbers(m.group(4), source, f"[{section}] MF params")))
    return mfs


def _close(a: float, b: float, scale: float) -> bool:
    return abs(a - b) <= _RTOL * scale


def _input_gain(mfs: list[tuple[str, str, list[float]]], source: str,
                section: str) -> tuple[float, str]:
    """The gain of one input from its seven sets, and the shape of its end sets."""
    if len(mfs) != N_SETS:
        raise _fail(source, f"[{section}] must have {N_SETS} sets (NB..PB), got {len(mfs)}")
    types = [t for _, t, _ in mfs]
    ends = {types[0], types[-1]}
    if any(t != "trimf" for t in types[1:-1]) or not ends <= set(END_SETS) or len(ends) != 1:
        raise _fail(source, f"[{section}]: expected trimf sets with NB and PB both trimf or both "
                            f"trapmf, got {', '.join(types)}")
    for name, t, p in mfs:
        if len(p) != (4 if t == "trapmf" else 3) or not all(math.isfinite(v) for v in p):
            raise _fail(source, f"[{section}] set {name!r}: {t} needs {4 if t == 'trapmf' else 3} "
                                f"finite parameters, got {p}")
    edge = mfs[-1][2][1]  # PB's apex (trimf b, trapmf b)
    if not edge > 0:
        raise _fail(source, f"[{section}]: PB's apex must be positive, got {edge}")
    half = edge / _HALF
    end = types[0]
    for k, (name, t, p) in enumerate(mfs):
        apex = (k - _HALF) * half
        if t == "trimf":
            expected = [apex - half, apex, apex + half]
            got = p
        elif k == 0:
            expected, got = [-edge, -edge + half], p[2:]
            if not p[0] <= p[1] <= p[2]:
                raise _fail(source, f"[{section}] set {name!r}: trapmf needs a <= b <= c <= d")
        else:
            expected, got = [edge - half, edge], p[:2]
            if not p[1] <= p[2] <= p[3]:
                raise _fail(source, f"[{section}] set {name!r}: trapmf needs a <= b <= c <= d")
        if not all(_close(a, b, edge) for a, b in zip(got, expected)):
            raise _fail(source, f"[{section}] set {name!r} is not the evenly spaced triangle "
                                f"{fis_vector(expected)} of our controller (got {fis_vector(p)})")
    if end == "trapmf":
        reach = min(-mfs[0][2][1], mfs[-1][2][2])
        if reach < 1e6 * edge:
            warnings.warn(f"{source}: [{section}] NB/PB shoulders end at {reach:g}; beyond, the "
                          f"toolbox's sets fall to 0 while ours saturate", FisWarning, stacklevel=3)
    else:
        warnings.warn(f"{source}: [{section}] NB and PB are triangles: beyond +-{edge:g} the "
                      f"toolbox's sets fall to 0 while ours saturate", FisWarning, stacklevel=3)
    return 1.0 / edge, end


def _output(mfs: list[tuple[str, str, list[float]]], out_range: list[float], source: str
            ) -> tuple[list[float], float]:
    if len(mfs) != N_SETS or any(t != "trimf" or len(p) != 3 for _, t, p in mfs):
        raise _fail(source, f"[Output1] must have {N_SETS} trimf sets, got "
                            f"{', '.join(t for _, t, _ in mfs)}")
    widths = [(p[1] - p[0], p[2] - p[1]) for _, _, p in mfs]
    w = widths[0][0]
    scale = max([abs(v) for _, _, p in mfs for v in p] + [1.0])
    if not all(math.isfinite(v) for _, _, p in mfs for v in p) or not w > 0 or not all(
            _close(a, w, scale) and _close(b, w, scale) for a, b in widths):
        raise _fail(source, "[Output1] sets must be symmetric triangles of one common half-width "
                            "(eq. 11 uses their centres and equal areas)")
    centres = [p[1] for _, _, p in mfs]
    lo, hi = out_range
    step = (hi - lo) / (FIS_NUM_POINTS - 1)
    k = w / step
    inside = all(c - w >= lo - _RTOL * scale and c + w <= hi + _RTOL * scale for c in centres)
    if not inside or abs(k - round(k)) > 1e-6 or round(k) < 1:
        warnings.warn(f"{source}: the toolbox samples these output sets inexactly (half-width "
                      f"{w:g} is not a multiple of the {FIS_NUM_POINTS}-point spacing {step:g}, "
                      f"or a set leaves the range); imported as eq. 11 exactly", FisWarning,
                      stacklevel=3)
    return centres, w


def _rules(lines: list[str], source: str) -> None:
    seen: dict[tuple[int, int], int] = {}
    for line in lines:
        m = _RULE_LINE.match(line)
        if not m:
            raise _fail(source, f"[Rules]: cannot read rule {line!r}")
        ante = _numbers(m.group(1), source, "rule antecedent")
        cons = _numbers(m.group(2), source, "rule consequent")
        weight, connection = float(m.group(3)), int(m.group(4))
        if len(ante) != 2 or len(cons) != 1:
            raise _fail(source, f"[Rules]: rule {line!r} must have 2 inputs and 1 output")
        if weight != 1.0 or connection != 1:
            raise _fail(source, f"[Rules]: rule {line!r}: only weight 1 and AND (connection 1) "
                                "rules are our controller's")
        i, j, k = int(ante[0]), int(ante[1]), int(cons[0])
        if not (1 <= i <= N_SETS and 1 <= j <= N_SETS and 1 <= k <= N_SETS) or any(
                v != int(v) for v in ante + cons):
            raise _fail(source, f"[Rules]: rule {line!r}: set indices must be 1..{N_SETS} (no NOT, "
                                "no missing input)")
        if (i, j) in seen:
            raise _fail(source, f"[Rules]: two rules for e = {SET_NAMES[i - 1]}, "
                                f"de = {SET_NAMES[j - 1]}")
        seen[(i, j)] = k
        if k - 1 != RULE_TABLE[i - 1][j - 1]:
            raise _fail(source, f"[Rules]: rule {line!r} concludes {SET_NAMES[k - 1]}, Table 1 "
                                f"says {SET_NAMES[RULE_TABLE[i - 1][j - 1]]}: not our rule table")
    if len(seen) != N_SETS * N_SETS:
        raise _fail(source, f"[Rules]: expected the {N_SETS * N_SETS} rules of Table 1, got "
                            f"{len(seen)}")


def parse_fis(text: str, source: str = "<fis>") -> FisController:
    """Read a ``.fis`` file's text as one of our controllers, or refuse it.

    Parameters
    ----------
    text : str
        The file's content (MATLAB's format; ``#`` and ``%`` comment lines
        and blank lines are skipped).
    source : str
        Name used in messages.

    Returns
    -------
    FisController
        Centres, gains and settings.

    Raises
    ------
    ValueError
        One line naming the file and what is not our controller: not
        Mamdani, not 2 inputs and 1 output, an AND other than ``prod`` or
        ``min``, an implication other than ``prod``, an aggregation other
        than ``sum``, a defuzzification other than ``centroid``, input sets
        that are not seven evenly spaced triangles (NB and PB may be
        ``trapmf`` shoulders), output sets that are not symmetric triangles
        of one half-width, or rules other than the 49 of Table 1.

    Warns
    -----
    FisWarning
        When the toolbox computes the file differently from the imported
        controller somewhere: triangular (not saturating) NB and PB, short
        shoulders, or output sets its 101 samples do not integrate exactly.
    """
    sections = _sections(text, source)
    for key in ("System", "Input1", "Input2", "Output1", "Rules"):
        if key not in sections:
            raise _fail(source, f"no [{key}] section (need 2 inputs, 1 output and rules)")
    system = _entries(sections["System"], source, "System")
    fis_type = _string(system, "Type", source, "System").lower()
    if fis_type != "mamdani":
        raise _fail(source, f"Type {fis_type!r}: only Mamdani systems are our controller")
    counts = {key: _integer(system, key, source, "System")
              for key in ("NumInputs", "NumOutputs", "NumRules")}
    if (counts["NumInputs"], counts["NumOutputs"]) != (2, 1) or len(sections) != 5:
        raise _fail(source, f"{counts['NumInputs']} inputs and {counts['NumOutputs']} outputs: "
                            "our controller has 2 inputs (e, de) and 1 output (u)")
    methods = {key: _string(system, key, source, "System").lower()
               for key in ("AndMethod", "ImpMethod", "AggMethod", "DefuzzMethod")}
    if methods["AndMethod"] not in AND_OPS:
        raise _fail(source, f"AndMethod {methods['AndMethod']!r}: must be one of "
                            f"{', '.join(AND_OPS)}")
    for key, want, why in (("ImpMethod", "prod", "scaled output sets"),
                           ("AggMethod", "sum", "rules summed individually, eq. 11"),
                           ("DefuzzMethod", "centroid", "centre of gravity, eq. 11")):
        if methods[key] != want:
            raise _fail(source, f"{key} {methods[key]!r}: our controller is {key} '{want}' "
                                f"({why}); this file is a different controller")
    gains, ends = [], []
    for section in ("Input1", "Input2"):
        g, end = _input_gain(_mfs(sections[section], source, section), source, section)
        gains.append(g)
        ends.append(end)
    output = _entries(sections["Output1"], source, "Output1")
    out_range = _numbers(_string(output, "Range", source, "Output1").strip("[]"), source,
                         "[Output1] Range")
    if len(out_range) != 2 or not out_range[0] < out_range[1]:
        raise _fail(source, f"[Output1] Range must be [low high] with low < high, got {out_range}")
    centres, w = _output(_mfs(sections["Output1"], source, "Output1"), out_range, source)
    if counts["NumRules"] != len(sections["Rules"]):
        raise _fail(source, f"NumRules={counts['NumRules']} but [Rules] has "
                            f"{len(sections['Rules'])} rules")
    _rules(sections["Rules"], source)
    name = system.get("Name", "controller").strip().strip("'\"")
    return FisController(
        centres=tuple(float(c) for c in centres), gain_e=gains[0], gain_de=gains[1],
        settings=FuzzySettings(and_op=methods["AndMethod"], implication="prod", defuzz="cog"),
        name=name, output_range=(out_range[0], out_range[1]), output_half_width=w,
        end_sets=ends[0] if ends[0] == ends[1] else "trimf")


def read_fis(path: str | Path) -> FisController:
    """Read a ``.fis`` file as one of our controllers (see :func:`parse_fis`).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    FisController
        Centres, gains and settings.

    Raises
    ------
    ValueError
        When the file is missing, too large, not text, or not our controller.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path} does not exist or is not a file")
    if path.stat().st_size > MAX_FIS_BYTES:
        raise ValueError(f"{path} is larger than {MAX_FIS_BYTES} bytes: not a controller's .fis")
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path} is not a text file: {exc.reason} at byte {exc.start}") from None
    return parse_fis(text, str(path))
