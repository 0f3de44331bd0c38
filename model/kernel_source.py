"""C source of the lane kernels: CasADi's cost step rewritten for L lanes.

CasADi generates the cost step (:attr:`model.integrator.CostStepper.step`)
as straight-line C on scalar work variables. :func:`kernel_source` reads it
into single-assignment form, checks that every line is one of a short list
of lane-wise forms (anything else is refused with :class:`KernelUnavailable`),
and writes it again for ``casadi_real`` a GCC vector of L doubles (L = 4 or
8), or a plain double (L = 1, the scalar twin of the vector kernel):

- every ``+ - * /`` and ``sqrt`` is the same IEEE operation on each lane;
  CasADi's ``fmin``/``fmax``/``fabs``/``sign`` (ternaries under
  ``-std=gnu89``) become lane-wise selects with the same outcome for ties,
  signed zeros and NaN; a comparison gives 1.0 or 0.0 as ``(double)(x<y)``;
- values that depend only on the constants ``c = [p; theta; h]`` are
  computed once per call (hoisting: same operations, same bits);
- ``sin`` is libm's on each lane, or with ``sine="polynomial"``
  :data:`model.compiled.SINE_POLYNOMIAL`;
- with ``reciprocals=True`` a division by a run constant becomes a
  multiplication by its reciprocal, computed once per call (93 of the 117
  divisions of the closed-loop step). This and the polynomial change the
  model's arithmetic at the last-bit level, in both kernels alike.

Compiled with ``-ffp-contract=off`` (no fused multiply-add), each lane gives
the scalar kernel's numbers to the last bit.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import casadi as ca

from .compiled import SINE_POLYNOMIAL, generate_source

__all__ = ["KernelUnavailable", "KernelArithmetic", "kernel_source", "LANE_COUNTS"]

LANE_COUNTS = (1, 4, 8)
"""Supported lanes: scalar twin, AVX2, AVX-512."""
CONSTANT_ARG = 3
"""Index of the step's input ``c`` (run constants)."""


class KernelUnavailable(RuntimeError):
    """The lane kernel cannot be built or loaded here (the scalar one is used)."""


@dataclass(frozen=True)
class KernelArithmetic:
    """How the kernel computes, beyond CasADi's expression.

    Parameters
    ----------
    sine : {"libm", "polynomial"}
    reciprocals : bool
        Divisions by run constants as multiplications by reciprocals.
    """

    sine: str = "libm"
    reciprocals: bool = False

    @property
    def exact(self) -> bool:
        """Whether the kernel computes exactly what CasADi's own C does."""
        return self.sine == "libm" and not self.reciprocals


_V = r"a\d+"
_NUM = r"-?(?:\d+\.\d*|\.\d+|\d+)(?:e[-+]?\d+)?"
_FUNCS1 = {"casadi_fabs", "casadi_sign", "casadi_sq", "sqrt", "sin"}
_FUNCS2 = {"casadi_fmin", "casadi_fmax"}
_BINARY = {"+", "-", "*", "/", "<", "<=", "==", "!="}


@dataclass
class _Value:
    op: str           # "in", "num", "neg", a binary operator or a function name
    args: tuple       # value ids, or (arg index, element) for "in", or (text,) for "num"
    const: bool       # depends only on c and literals


def _parse(source: str) -> tuple[list[_Value], list[tuple[int, int, int]]]:
    """Single-assignment values and outputs ``(res index, element, value)`` of ``casadi_f0``."""
    head = re.search(r"^static int casadi_f0\(const casadi_real\*\* arg, casadi_real\*\* res, "
                     r"casadi_int\* iw, casadi_real\* w, int mem\) \{\n", source, re.M)
    if head is None or "casadi_f1" in source:
        raise KernelUnavailable("the generated step is not one straight-line function")
    body = source[head.end():source.index("\n}\n", head.end())]
    values: list[_Value] = []
    current: dict[str, int] = {}
    outputs = []

    def new(op: str, args: tuple, const: bool) -> int:
        values.append(_Value(op, args, const))
        return len(values) - 1

    def ref(name: str) -> int:
        if name not in current:
            raise KernelUnavailable(f"variable {name} read before it is set")
        return current[name]

    def operand(text: str) -> int:
        return ref(text) if re.fullmatch(_V, text) else new("num", (text,), True)

    for raw in body.splitlines():
        s = raw.strip()
        if not s or s == "return 0;" or re.fullmatch(rf"casadi_real {_V}(?:, {_V})*;", s):
            continue
        m = re.fullmatch(rf"if \(res\[(\d+)\]!=0\) res\[\1\]\[(\d+)\]=({_V});", s)
        if m:
            outputs.append((int(m[1]), int(m[2]), ref(m[3])))
            continue
        m = re.fullmatch(rf"({_V})=(.*);", s)
        if m is None:
            raise KernelUnavailable(f"generated line not known to be lane-wise: {s!r}")
        dest, e = m.groups()
        if mm := re.fullmatch(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0", e):
            i, k = int(mm[1]), int(mm[2])
            v = new("in", (i, k), i == CONSTANT_ARG)
        elif re.fullmatch(_NUM, e):
            v = new("num", (e,), True)
        elif mm := re.fullmatch(rf"\(-({_V})\)", e):
            a = ref(mm[1])
            v = new("neg", (a,), values[a].const)
        elif mm := re.fullmatch(rf"\(({_V}|{_NUM})(<=|<|==|!=|[-+*/])({_V}|{_NUM})\)", e):
            a, b = operand(mm[1]), operand(mm[3])
            v = new(mm[2], (a, b), values[a].const and values[b].const)
        elif mm := re.fullmatch(rf"([a-z_]+)\(({_V})\)", e):
            if mm[1] not in _FUNCS1:
                raise KernelUnavailable(f"function {mm[1]} not known to be lane-wise")
            a = ref(mm[2])
            v = new(mm[1], (a,), values[a].const)
        elif mm := re.fullmatch(rf"([a-z_]+)\(({_V}),({_V})\)", e):
            if mm[1] not in _FUNCS2:
                raise KernelUnavailable(f"function {mm[1]} not known to be lane-wise")
            a, b = ref(mm[2]), ref(mm[3])
            v = new(mm[1], (a, b), values[a].const and values[b].const)
        else:
            raise KernelUnavailable(f"generated line not known to be lane-wise: {s!r}")
        current[dest] = v
    return values, outputs


_COMPARE = {"<": "casadi_vlt", "<=": "casadi_vle", "==": "casadi_veq", "!=": "casadi_vne"}
_CALL = {"sqrt": "casadi_vsqrt", "sin": "casadi_vsin"}


def _expr(v: _Value, name, sine: str) -> str:
    if v.op == "in":
        return f"arg{v.args[0]}[{v.args[1]}]"
    if v.op == "num":
        return f"casadi_vset({v.args[0]})"
    if v.op == "neg":
        return f"(-{name(v.args[0])})"
    if v.op in _COMPARE:
        return f"{_COMPARE[v.op]}({name(v.args[0])},{name(v.args[1])})"
    if v.op in _BINARY:
        return f"({name(v.args[0])}{v.op}{name(v.args[1])})"
    fn = "casadi_sinpoly" if v.op == "sin" and sine == "polynomial" else _CALL.get(v.op, v.op)
    return f"{fn}({', '.join(name(a) for a in v.args)})"


def _prelude(lanes: int, sine: str) -> str:
    if lanes == 1:
        types = """typedef double casadi_real;
typedef long long casadi_vmask;
static inline casadi_real casadi_vset(double x) { return x; }
#define CASADI_SEL(c, x, y) ((c) ? (x) : (y))
static inline casadi_real casadi_vsqrt(casadi_real x) { return sqrt(x); }
static inline casadi_real casadi_vsin(casadi_real x) { return sin(x); }
#define CASADI_VCMP(NAME, OP) static inline casadi_real NAME(casadi_real x, casadi_real y) { \\
  return (casadi_real)(x OP y); }
"""
    else:
        sqrt = {8: "_mm512_sqrt_pd((__m512d)x)", 4: "_mm256_sqrt_pd((__m256d)x)"}[lanes]
        ones = ", ".join(["x"] * lanes)
        types = f"""#include <immintrin.h>
typedef double casadi_real __attribute__((vector_size({8 * lanes})));
typedef long long casadi_vmask __attribute__((vector_size({8 * lanes})));
static inline casadi_real casadi_vset(double x) {{ casadi_real v = {{{ones}}}; return v; }}
static inline casadi_real casadi_vsel(casadi_vmask m, casadi_real a, casadi_real b) {{
  return (casadi_real)((m & (casadi_vmask)a) | (~m & (casadi_vmask)b));
}}
#define CASADI_SEL(c, x, y) casadi_vsel((casadi_vmask)(c), x, y)
static inline casadi_real casadi_vsqrt(casadi_real x) {{ return (casadi_real){sqrt}; }}
static inline casadi_real casadi_vsin(casadi_real x) {{
  casadi_real r; int i;
  for (i=0; i<{lanes}; ++i) r[i] = sin(x[i]);
  return r;
}}
/* comparisons give 1.0 or 0.0, as (double)(x<y) does */
#define CASADI_VCMP(NAME, OP) static inline casadi_real NAME(casadi_real x, casadi_real y) {{ \\
  return (casadi_real)((casadi_vmask)(x OP y) & (casadi_vmask)casadi_vset(1.)); }}
"""
    poly = ""
    if sine == "polynomial":
        first = re.search(r"p = (\S+);", SINE_POLYNOMIAL)[1]
        poly = SINE_POLYNOMIAL.replace(f"p = {first};", f"p = casadi_vset({first});", 1)
    return f"""/* cost step for {lanes} lane(s), generated by model.kernel_source */
#include <math.h>
#define casadi_int long long int
{types}
/* CasADi's gnu89 helpers, lane by lane: x>y ? x : y, x<y ? x : y, x>0 ? x : -x, ... */
static inline casadi_real casadi_fmax(casadi_real x, casadi_real y) {{
  return CASADI_SEL(x>y, x, y);
}}
static inline casadi_real casadi_fmin(casadi_real x, casadi_real y) {{
  return CASADI_SEL(x<y, x, y);
}}
static inline casadi_real casadi_fabs(casadi_real x) {{
  return CASADI_SEL(x>casadi_vset(0.), x, -x);
}}
static inline casadi_real casadi_sign(casadi_real x) {{
  return CASADI_SEL(x<casadi_vset(0.), casadi_vset(-1.),
                    CASADI_SEL(x>casadi_vset(0.), casadi_vset(1.), x));
}}
static inline casadi_real casadi_sq(casadi_real x) {{ return x*x; }}
CASADI_VCMP(casadi_vlt, <)
CASADI_VCMP(casadi_vle, <=)
CASADI_VCMP(casadi_veq, ==)
CASADI_VCMP(casadi_vne, !=)
{poly}"""


def kernel_source(step: ca.Function, lanes: int,
                  arithmetic: KernelArithmetic | None = None) -> str:
    """C of the lane kernel of a cost step.

    Parameters
    ----------
    step : casadi.Function
        ``(x, a, d, c) -> (x_next, a_next)``, an SX Function
        (:attr:`model.integrator.CostStepper.step`).
    lanes : int
        1 (scalar twin), 4 (AVX2) or 8 (AVX-512).
    arithmetic : KernelArithmetic, optional

    Returns
    -------
    str
        A C file exporting ``{step name}_lanes(x0, a0, D, c, x, a, n_steps)``:
        arrays of vectors (lane-interleaved: ``n`` entries of L runs are an
        array (n, L)), ``D`` holding ``n_steps`` columns of ``d``.

    Raises
    ------
    KernelUnavailable
        If a generated line is not one of the known lane-wise forms.
    """
    if lanes not in LANE_COUNTS:
        raise ValueError(f"lanes must be one of {LANE_COUNTS}, got {lanes}")
    arithmetic = arithmetic or KernelArithmetic()
    values, outputs = _parse(generate_source(step))
    n_in = [int(step.nnz_in(i)) for i in range(step.n_in())]
    if step.n_in() != 4 or step.n_out() != 2:
        raise KernelUnavailable("the step must be (x, a, d, c) -> (x_next, a_next)")
    # reciprocals of run constants that divide varying values
    recip: dict[int, int] = {}
    for v in list(values):
        if arithmetic.reciprocals and v.op == "/" and not v.const and values[v.args[1]].const:
            b = v.args[1]
            if b not in recip:
                one = len(values)
                values.append(_Value("num", ("1.",), True))
                values.append(_Value("/", (one, b), True))
                recip[b] = len(values) - 1
            v.op, v.args = "*", (v.args[0], recip[b])
    used_by_step = sorted({a for v in values if not v.const and v.op != "in"
                           for a in v.args if values[a].const and values[a].op != "num"}
                          | {v for _, _, v in outputs if values[v].const})
    slot = {v: i for i, v in enumerate(used_by_step)}
    live = _live_constants(values, used_by_step)
    pre_name = lambda i: f"k{i}"  # noqa: E731
    pre = [f"  casadi_real k{i} = {_expr(values[i], pre_name, arithmetic.sine)};"
           for i in range(len(values)) if i in live]
    pre += [f"  K[{slot[v]}] = k{v};" for v in used_by_step]

    def step_name(i: int) -> str:
        if values[i].const:
            if values[i].op == "num":
                return _expr(values[i], step_name, arithmetic.sine)
            return f"K[{slot[i]}]"
        return f"v{i}"

    body = [f"  const casadi_real v{i} = {_expr(v, step_name, arithmetic.sine)};"
            for i, v in enumerate(values) if not v.const]
    body += [f"  res{r}[{k}] = {step_name(v)};" for r, k, v in outputs]
    nx, na, nd, nc = n_in
    nk = max(1, len(used_by_step))
    name = step.name()
    return _prelude(lanes, arithmetic.sine) + f"""
/* run constants of the step ({len(used_by_step)} values) */
static void casadi_pre(const casadi_real* arg3, casadi_real* K) {{
{chr(10).join(pre)}
}}

static void casadi_step(const casadi_real* arg0, const casadi_real* arg1,
                        const casadi_real* arg2, const casadi_real* K,
                        casadi_real* res0, casadi_real* res1) {{
{chr(10).join(body)}
}}

int {name}_lanes(const casadi_real* x0, const casadi_real* a0, const casadi_real* D,
                 const casadi_real* c, casadi_real* x, casadi_real* a, casadi_int n_steps) {{
  casadi_real xa[{nx}], xb[{nx}], aa[{na}], ab[{na}], K[{nk}];
  casadi_real *xi = xa, *xo = xb, *ai = aa, *ao = ab, *t;
  casadi_int j;
  int i;
  for (i=0; i<{nx}; ++i) xa[i] = x0[i];
  for (i=0; i<{na}; ++i) aa[i] = a0[i];
  casadi_pre(c, K);
  for (j=0; j<n_steps; ++j) {{
    casadi_step(xi, ai, D + j*{nd}, K, xo, ao);
    t = xi; xi = xo; xo = t;
    t = ai; ai = ao; ao = t;
  }}
  for (i=0; i<{nx}; ++i) x[i] = xi[i];
  for (i=0; i<{na}; ++i) a[i] = ai[i];
  return 0;
}}
"""


def _live_constants(values: list[_Value], roots: list[int]) -> set[int]:
    """Run-constant values needed to compute ``roots``."""
    live: set[int] = set()
    stack = list(roots)
    while stack:
        i = stack.pop()
        if i in live:
            continue
        live.add(i)
        if values[i].op not in ("in", "num"):
            stack.extend(values[i].args)
    return live
