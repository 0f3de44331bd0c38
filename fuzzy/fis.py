"""MATLAB Fuzzy Logic Toolbox ``.fis`` files of the Mamdani controller: the layout and the writer.

One ``.fis`` file holds one controller (two inputs ``e`` [m] and ``de``
[m/s], one output ``u`` [N], seven sets each, the 49 rules of Table 1).
The file is written so that the toolbox's ``evalfis`` (and the Simulink
Fuzzy Logic Controller block, and the Octave fuzzy-logic-toolkit it is
modelled on) computes *exactly* our controller, eq. (11), not an
approximation of it; docs/export.md gives the argument and the checks.

* **Methods.** ``AndMethod`` is ours (``prod`` or ``min``);
  ``ImpMethod='prod'`` scales each output triangle by its rule's strength,
  ``AggMethod='sum'`` adds the 49 implied sets rule by rule (eq. 11 sums
  the rules individually), ``DefuzzMethod='centroid'``.
* **Output sets.** The toolbox's centroid is sampled on ``num_points``
  equally spaced points of the output ``Range`` (101 by default in MATLAB,
  Simulink, Octave and fuzzylab). A sampled centroid
  ``sum_i x_i F(x_i) / sum_i F(x_i)`` of ``F = sum_q a_q tri(x; b_q, w)``
  is exact for *any* real centres ``b_q`` when the half-width ``w`` is an
  integer multiple ``k h`` of the spacing ``h`` and every triangle lies
  inside the range (hat functions of support ``2 k h`` reproduce constants
  and linear functions on a uniform grid). :func:`output_layout` chooses a
  symmetric range ``[-R, R]`` and ``w = k h`` with ``k = (num_points - 1) //
  20`` (5 for 101 points: ``w = R / 10``).
* **Input sets.** Apexes at ``(k - 3) / (3 g)``, half-width ``1 / (3 g)``,
  ``Range = [-1/g, 1/g]``. Our inputs saturate (NB and PB stay at 1 beyond
  the range). The toolbox evaluates the sets at the raw input, outside the
  range too (with a warning), so NB and PB are written as ``trapmf``
  shoulders whose flat top reaches :data:`SHOULDER_REACH`: exact for every
  input of magnitude up to ``1e300``. ``end_sets="trimf"`` writes seven
  ``trimf`` instead (exact inside the range only).

Only product implication with COG can be written exactly: a toolbox
``min`` implication clips the triangles at points between samples, and its
``mom`` takes the maximum of the aggregated set, not eq. (12) rule by rule;
:func:`check_exportable` refuses those settings.

The reader, which takes a ``.fis`` file back as one of our controllers or
refuses it, is :mod:`fuzzy.fis_reader`.
"""

from __future__ import annotations

import math
import re
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass

from model.workbench.validation import require_choice, require_finite, require_int, require_positive

from fuzzy.rules import N_SETS, RULE_TABLE, SET_NAMES
from fuzzy.settings import FuzzySettings

__all__ = [
    "FIS_NUM_POINTS",
    "COMMENT_WIDTH",
    "MAX_FIS_CENTRE",
    "SHOULDER_REACH",
    "END_SETS",
    "OutputLayout",
    "check_exportable",
    "output_layout",
    "fis_text",
    "fis_vector",
]

FIS_NUM_POINTS: int = 101
"""Output samples of MATLAB's ``evalfis`` (``NumSamplePoints``) and of the
Simulink block by default; Octave's fuzzy-logic-toolkit and fuzzylab use 101 too."""
SHOULDER_REACH: float = 1e300
"""Where the flat tops of the NB and PB shoulders end [input units]."""
END_SETS: tuple[str, ...] = ("trapmf", "trimf")
"""Shapes of NB and PB: saturating shoulders (exact everywhere) or triangles."""
_HALF = (N_SETS - 1) // 2

COMMENT_WIDTH: int = 100
"""Longest comment line written (characters): MATLAB's stand-alone C reader of ``.fis`` files
reads lines into 500-character buffers."""

MAX_FIS_CENTRE = 1e300
"""Largest output centre a ``.fis`` file takes [N] in magnitude: its output range, rounded
up with room for the triangles, must stay a finite double."""


@dataclass(frozen=True)
class OutputLayout:
    """Output range and set half-width of an exported controller.

    Attributes
    ----------
    range : tuple of float
        ``(-R, R)`` [N], the output ``Range``.
    half_width : float
        Half-width ``w = k h`` of every output triangle [N].
    step : float
        Sample spacing ``h = 2 R / (num_points - 1)`` [N].
    num_points : int
        Samples the layout is exact for (also every multiple of
        ``num_points - 1``, plus one).
    """

    range: tuple[float, float]
    half_width: float
    step: float
    num_points: int



def check_exportable(settings: FuzzySettings) -> None:
    """Refuse inference settings the toolbox cannot compute exactly.

    Parameters
    ----------
    settings : FuzzySettings
        The controller's AND, implication and defuzzifier.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        For min implication or mean of maximum (one line, naming the setting).
    """
    if settings.defuzz != "cog":
        raise ValueError(
            f"a .fis file cannot hold this controller exactly: defuzz {settings.defuzz!r} "
            "(eq. 12 over individual rules) is not the toolbox's mom of the aggregated set; "
            "only product implication with COG is exact (export it as JSON or C)")
    if settings.implication != "prod":
        raise ValueError(
            f"a .fis file cannot hold this controller exactly: implication "
            f"{settings.implication!r} clips the output triangles between the toolbox's "
            "samples; only product implication with COG is exact (export it as JSON or C)")


def _nice_ceil(x: float) -> float:
    """Smallest number of two significant digits that is >= ``x`` (> 0)."""
    exponent = math.floor(math.log10(x)) - 1
    mantissa = math.ceil(x / 10.0 ** exponent)
    while float(f"{mantissa}e{exponent}") < x:
        mantissa += 1
    return float(f"{mantissa}e{exponent}")


def output_layout(centres: Sequence[float], num_points: int = FIS_NUM_POINTS) -> OutputLayout:
    """Output range and half-width for which the toolbox's sampled centroid is exact.

    Parameters
    ----------
    centres : sequence of float
        Output centres [N].
    num_points : int
        Samples of the output range in the toolbox (``evalfis``'s
        ``NumSamplePoints``, default 101); at least 5.

    Returns
    -------
    OutputLayout
        Range ``[-R, R]`` with ``R`` the smallest two-digit number such that
        every triangle ``b +- w`` fits, ``w = k h``, ``k = max(1,
        (num_points - 1) // 20)``, ``h = 2 R / (num_points - 1)``; ``R = 1``
        N when every centre is 0.
    """
    n = require_int("num_points", num_points, 5)
    c = [require_finite(f"centre c{k + 1}", v, "N") for k, v in enumerate(centres)]
    k = max(1, (n - 1) // 20)
    fraction = 2.0 * k / (n - 1)  # w / R
    top = max(abs(v) for v in c)
    if top > MAX_FIS_CENTRE:
        k_top = max(range(len(c)), key=lambda j: abs(c[j]))
        raise ValueError(f"centre c{k_top + 1} = {c[k_top]!r} N is too large for a .fis output "
                         f"range (at most {MAX_FIS_CENTRE:g} N in magnitude)")
    radius = 1.0 if top == 0.0 else _nice_ceil(top / (1.0 - fraction))
    while top + radius * fraction > radius:  # rounding in the division above
        radius = _nice_ceil(radius * (1.0 + 1e-9))
    step = 2.0 * radius / (n - 1)
    return OutputLayout((-radius, radius), k * step, step, n)


def _num(x: float) -> str:
    """A float as the shortest text that reads back to the same double."""
    text = repr(float(x))
    return "0" if text in ("0.0", "-0.0") else text.removesuffix(".0")


def fis_vector(values: Sequence[float]) -> str:
    """A vector as the ``.fis`` format writes it: ``[a b c]``.

    Parameters
    ----------
    values : sequence of float
        The numbers, in their units (a range or a set's parameters).

    Returns
    -------
    str
        The numbers in brackets, separated by spaces, each the shortest text
        that reads back to the same double.
    """
    return "[" + " ".join(_num(v) for v in values) + "]"


def _input_section(index: int, name: str, gain: float, end_sets: str) -> list[str]:
    apexes = [(k - _HALF) / (3.0 * gain) for k in range(-1, N_SETS + 1)]  # with the outer feet
    edge = apexes[-2]
    lines = [f"[Input{index}]", f"Name='{name}'", f"Range={fis_vector([-edge, edge])}",
             f"NumMFs={N_SETS}"]
    for k, set_name in enumerate(SET_NAMES):
        left, apex, right = apexes[k], apexes[k + 1], apexes[k + 2]
        if k == 0 and end_sets == "trapmf":
            mf, params = "trapmf", [-2.0 * SHOULDER_REACH, -SHOULDER_REACH, apex, right]
        elif k == N_SETS - 1 and end_sets == "trapmf":
            mf, params = "trapmf", [left, apex, SHOULDER_REACH, 2.0 * SHOULDER_REACH]
        else:
            mf, params = "trimf", [left, apex, right]
        lines.append(f"MF{k + 1}='{set_name}':'{mf}',{fis_vector(params)}")
    return lines


def fis_text(
    centres: Sequence[float],
    gains: Sequence[float],
    settings: FuzzySettings | None = None,
    *,
    name: str = "controller",
    num_points: int = FIS_NUM_POINTS,
    end_sets: str = "trapmf",
    variable_names: Sequence[str] = ("e", "de", "u"),
    description: Sequence[str] = (),
) -> str:
    """The ``.fis`` file (MATLAB's format, version 2.0) of one controller.

    Parameters
    ----------
    centres : sequence of 7 float
        Output centres ``c1..c7`` [N].
    gains : sequence of 2 float
        ``(g_e [1/m], g_de [s/m])``, positive; the input ranges are
        ``+-1/g``.
    settings : FuzzySettings, optional
        Product or min AND; product implication and COG (checked by
        :func:`check_exportable`). Product, product, COG by default.
    name : str
        The FIS ``Name`` (letters, digits and ``_``, starting with a letter).
    num_points : int
        Output samples the toolbox will use (see :func:`output_layout`).
    end_sets : {"trapmf", "trimf"}
        Shape of NB and PB: saturating shoulders (exact for every input) or
        triangles (exact inside the input range only).
    variable_names : sequence of 3 str
        ``Name`` of Input1 (the error), Input2 (its rate) and Output1
        (letters, digits and ``_``, starting with a letter; ``e``, ``de``,
        ``u`` by default).
    description : sequence of str
        Lines written as ``%`` comments before ``[System]`` (units, sign
        convention ...), each wrapped at :data:`COMMENT_WIDTH` characters
        (a word longer than that stays whole): every reader of the format skips them (MATLAB's
        ``readfis`` lines starting with ``%``, Octave's toolkit and fuzzylab
        ``%`` and ``#``, :func:`fuzzy.fis_reader.parse_fis`).

    Returns
    -------
    str
        The file's text, lines ending in ``\\n``.

    Raises
    ------
    ValueError
        For settings the toolbox cannot compute exactly, a wrong number of
        centres, non-finite centres, non-positive gains, a bad name or a
        description line that holds a line break.
    """
    s = settings if settings is not None else FuzzySettings()
    check_exportable(s)
    require_choice("end_sets", end_sets, END_SETS)
    names = [str(v) for v in variable_names]
    if len(names) != 3:
        raise ValueError(f"need 3 variable names (error, rate, output), got {len(names)}")
    for label, value in zip(("FIS name", "input 1 name", "input 2 name", "output name"),
                            [name, *names]):
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]{0,62}", value):
            raise ValueError(f"{label} must be a letter then letters, digits or _, got {value!r}")
    comments = [str(line) for line in description]
    if any("\n" in line or "\r" in line for line in comments):
        raise ValueError("a description line must not hold a line break")
    c = [float(v) for v in centres]
    if len(c) != N_SETS:
        raise ValueError(f"need {N_SETS} centres, got {len(c)}")
    if len(gains) != 2:
        raise ValueError(f"need 2 gains (g_e, g_de), got {len(gains)}")
    g = [require_positive("gain_e", gains[0], "1/m"), require_positive("gain_de", gains[1], "s/m")]
    for label, value in zip(("gain_e", "gain_de"), g):
        if not math.isfinite(value) or 1.0 / value >= SHOULDER_REACH / 10:
            raise ValueError(f"{label} must be finite and above {10 / SHOULDER_REACH:g}, got {value}")
    layout = output_layout(c, num_points)
    w = layout.half_width
    lines = [f"% {part}" for line in comments
             for part in (textwrap.wrap(line, COMMENT_WIDTH - 2, break_long_words=False,
                                        break_on_hyphens=False) or [""])]
    lines = [line.rstrip() for line in lines] + (["%"] if comments else [])
    lines += ["[System]", f"Name='{name}'", "Type='mamdani'", "Version=2.0", "NumInputs=2",
             "NumOutputs=1", f"NumRules={N_SETS * N_SETS}", f"AndMethod='{s.and_op}'",
             "OrMethod='max'", "ImpMethod='prod'", "AggMethod='sum'", "DefuzzMethod='centroid'",
             ""]
    lines += _input_section(1, names[0], g[0], end_sets) + [""]
    lines += _input_section(2, names[1], g[1], end_sets) + [""]
    lines += ["[Output1]", f"Name='{names[2]}'", f"Range={fis_vector(layout.range)}", f"NumMFs={N_SETS}"]
    lines += [f"MF{k + 1}='{SET_NAMES[k]}':'trimf',{fis_vector([b - w, b, b + w])}"
              for k, b in enumerate(c)]
    lines += ["", "[Rules]"]
    lines += [f"{i + 1} {j + 1}, {RULE_TABLE[i][j] + 1} (1) : 1"
              for i in range(N_SETS) for j in range(N_SETS)]
    return "\n".join(lines) + "\n"
