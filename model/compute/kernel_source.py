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
- ``sin`` is libm's on each lane, remembered per call site and lane (an
  argument whose bits repeat, as a saturated friction law's does, reuses
  its sine), the sines of one RK stage in one out-of-line call; or with
  ``sine="polynomial"`` :data:`model.compute.compiled.SINE_POLYNOMIAL`;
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

from model.compute.compiled import SINE_HORNER, SINE_POLYNOMIAL, SINE_RANGE2, generate_source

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
        The sine of the generated code (:attr:`model.compute.compiled.CompileOptions.sine`).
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


def _expr(v: _Value, name, sine: str, site: int = 0) -> str:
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
    if v.op == "sin" and sine == "polynomial":
        return f"casadi_sinpoly({name(v.args[0])})"
    if v.op == "sin":
        return f"casadi_vsin({name(v.args[0])}, memo + {2 * site})"
    return f"{_CALL.get(v.op, v.op)}({', '.join(name(a) for a in v.args)})"


_SCALAR_TYPES = """typedef double casadi_real;
static inline casadi_real casadi_vset(double x) { return x; }
static inline casadi_real casadi_vsqrt(casadi_real x) { return sqrt(x); }
/* sin, remembered per call site: m = {last argument, its sine} (bits compared) */
static inline casadi_real casadi_vsin(casadi_real x, casadi_real* m) {
  union { double d; long long i; } a, b;
  a.d = x; b.d = m[0];
  if (a.i != b.i) { m[0] = x; m[1] = sin(x); }
  return m[1];
}
/* n of them at once (sites m, m + 2, ...) */
static void casadi_vsin_n(int n, const casadi_real* x, casadi_real* r, casadi_real* m) {
  int k;
  for (k=0; k<n; ++k) r[k] = casadi_vsin(x[k], m + 2*k);
}
/* CasADi's gnu89 helpers */
static inline casadi_real casadi_fmax(casadi_real x, casadi_real y) { return x>y ? x : y; }
static inline casadi_real casadi_fmin(casadi_real x, casadi_real y) { return x<y ? x : y; }
static inline casadi_real casadi_fabs(casadi_real x) { return x>0 ? x : -x; }
static inline casadi_real casadi_sign(casadi_real x) { return x<0 ? -1 : x>0 ? 1 : x; }
static inline casadi_real casadi_vlt(casadi_real x, casadi_real y) { return x<y; }
static inline casadi_real casadi_vle(casadi_real x, casadi_real y) { return x<=y; }
static inline casadi_real casadi_veq(casadi_real x, casadi_real y) { return x==y; }
static inline casadi_real casadi_vne(casadi_real x, casadi_real y) { return x!=y; }
"""

_LANE_SIN = """typedef long long casadi_vmask __attribute__((vector_size(8 * LANES)));
/* libm's sin lane by lane, remembered per call site and lane: m = {last
   arguments, their sines}; a saturated friction law repeats its argument */
static inline casadi_real casadi_vsin(casadi_real x, casadi_real* m) {
  casadi_vmask a = (casadi_vmask)x, b = (casadi_vmask)m[0];
  casadi_real r = m[1];
  int i;
  for (i=0; i<LANES; ++i) if (a[i] != b[i]) r[i] = sin(x[i]);
  m[0] = x; m[1] = r;
  return r;
}
/* n of them at once (sites m, m + 2, ...), out of line: the step saves its
   vector registers once around this call instead of around every sin */
static __attribute__((noinline)) void casadi_vsin_n(int n, const casadi_real* x, casadi_real* r,
                                                    casadi_real* m) {
  int k;
  for (k=0; k<n; ++k) r[k] = casadi_vsin(x[k], m + 2*k);
}
"""
# MAXPD/MINPD return the second operand unless the first is greater/less
# (ties of zeros, NaN): exactly x>y ? x : y and x<y ? x : y; fabs is
# x>0 ? x : -x = max(x, -x) (so fabs(+0.) = -0. as in CasADi's helper).
# Ordered, non-signalling comparisons are C's <, <=, ==; != is unordered.
_VECTOR_TYPES = {
    8: """#include <immintrin.h>
#define LANES 8
typedef double casadi_real __attribute__((vector_size(64)));
static inline casadi_real casadi_vset(double x) { return (casadi_real)_mm512_set1_pd(x); }
static inline casadi_real casadi_vsqrt(casadi_real x) {
  return (casadi_real)_mm512_sqrt_pd((__m512d)x); }
static inline casadi_real casadi_fmax(casadi_real x, casadi_real y) {
  return (casadi_real)_mm512_max_pd((__m512d)x, (__m512d)y); }
static inline casadi_real casadi_fmin(casadi_real x, casadi_real y) {
  return (casadi_real)_mm512_min_pd((__m512d)x, (__m512d)y); }
static inline casadi_real casadi_fabs(casadi_real x) { return casadi_fmax(x, -x); }
static inline casadi_real casadi_sign(casadi_real x) {
  __m512d v = (__m512d)x, z = _mm512_setzero_pd();
  __m512d r = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, z, _CMP_GT_OQ), v, _mm512_set1_pd(1.));
  return (casadi_real)_mm512_mask_blend_pd(_mm512_cmp_pd_mask(v, z, _CMP_LT_OQ), r,
                                           _mm512_set1_pd(-1.)); }
#define CASADI_VCMP(NAME, PRED) static inline casadi_real NAME(casadi_real x, casadi_real y) { \\
  return (casadi_real)_mm512_maskz_mov_pd(_mm512_cmp_pd_mask((__m512d)x, (__m512d)y, PRED), \\
                                          _mm512_set1_pd(1.)); }
CASADI_VCMP(casadi_vlt, _CMP_LT_OQ)
CASADI_VCMP(casadi_vle, _CMP_LE_OQ)
CASADI_VCMP(casadi_veq, _CMP_EQ_OQ)
CASADI_VCMP(casadi_vne, _CMP_NEQ_UQ)
""" + _LANE_SIN,
    4: """#include <immintrin.h>
#define LANES 4
typedef double casadi_real __attribute__((vector_size(32)));
static inline casadi_real casadi_vset(double x) { return (casadi_real)_mm256_set1_pd(x); }
static inline casadi_real casadi_vsqrt(casadi_real x) {
  return (casadi_real)_mm256_sqrt_pd((__m256d)x); }
static inline casadi_real casadi_fmax(casadi_real x, casadi_real y) {
  return (casadi_real)_mm256_max_pd((__m256d)x, (__m256d)y); }
static inline casadi_real casadi_fmin(casadi_real x, casadi_real y) {
  return (casadi_real)_mm256_min_pd((__m256d)x, (__m256d)y); }
static inline casadi_real casadi_fabs(casadi_real x) { return casadi_fmax(x, -x); }
static inline casadi_real casadi_sign(casadi_real x) {
  __m256d v = (__m256d)x, z = _mm256_setzero_pd();
  __m256d r = _mm256_blendv_pd(v, _mm256_set1_pd(1.), _mm256_cmp_pd(v, z, _CMP_GT_OQ));
  return (casadi_real)_mm256_blendv_pd(r, _mm256_set1_pd(-1.), _mm256_cmp_pd(v, z, _CMP_LT_OQ)); }
#define CASADI_VCMP(NAME, PRED) static inline casadi_real NAME(casadi_real x, casadi_real y) { \\
  return (casadi_real)_mm256_and_pd(_mm256_cmp_pd((__m256d)x, (__m256d)y, PRED), \\
                                    _mm256_set1_pd(1.)); }
CASADI_VCMP(casadi_vlt, _CMP_LT_OQ)
CASADI_VCMP(casadi_vle, _CMP_LE_OQ)
CASADI_VCMP(casadi_veq, _CMP_EQ_OQ)
CASADI_VCMP(casadi_vne, _CMP_NEQ_UQ)
""" + _LANE_SIN,
}


def _prelude(lanes: int, sine: str) -> str:
    if lanes == 1:
        types = _SCALAR_TYPES
    else:
        types = _VECTOR_TYPES[lanes]
    poly = ""
    if sine == "polynomial" and lanes == 1:
        poly = SINE_POLYNOMIAL
    elif sine == "polynomial":
        first = re.search(r"p = (\S+);", SINE_HORNER)[1]
        horner = SINE_HORNER.replace(f"p = {first};", f"p = casadi_vset({first});", 1)
        poly = f"""
/* the polynomial sine of model.compute.compiled.SINE_POLYNOMIAL on every lane, libm's
   on the lanes out of its range (and NaN), as the scalar code branches; that
   rare case out of line, so the step does not save its registers for it */
static __attribute__((noinline, cold)) casadi_real casadi_sinfar(casadi_real x, casadi_real r,
                                                           casadi_vmask far) {{
  int i;
  for (i=0; i<LANES; ++i) if (far[i]) r[i] = sin(x[i]);
  return r;
}}
static inline casadi_real casadi_sinpoly(casadi_real x) {{
  casadi_real x2 = x*x, p, r;
  casadi_vmask far = (casadi_vmask)(x2 > casadi_vset({SINE_RANGE2!r})) | (casadi_vmask)(x2 != x2);
  long long any = 0;
  int i;
{horner}  r = x + (x*x2)*p;
  for (i=0; i<LANES; ++i) any |= far[i];
  return __builtin_expect(any != 0, 0) ? casadi_sinfar(x, r, far) : r;
}}
"""
    return f"""/* cost step for {lanes} lane(s), generated by model.compute.kernel_source */
#include <math.h>
#define casadi_int long long int
{types}
static inline casadi_real casadi_sq(casadi_real x) {{ return x*x; }}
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
        Sine and reciprocals (default: exactly CasADi's arithmetic).

    Returns
    -------
    str
        A C file exporting ``{step name}_lanes(x0, a0, D, c, x, a, n_steps,
        shared)``: arrays of vectors (lane-interleaved: ``n`` entries of L
        runs are an array (n, L)), ``D`` holding ``n_steps`` columns of
        ``d``, or with ``shared`` one column of doubles per step for all lanes.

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
    step_sines = [i for i, v in enumerate(values) if v.op == "sin" and not v.const]
    # memo slots: the step's sines (numbered as they are batched), then the constant ones
    sites = {i: len(step_sines) + j
             for j, i in enumerate(i for i, v in enumerate(values) if v.op == "sin" and v.const)}
    n_sines = len(step_sines) + len(sites)
    pre = [f"  casadi_real k{i} = {_expr(values[i], pre_name, arithmetic.sine, sites.get(i, 0))};"
           for i in range(len(values)) if i in live]
    pre += [f"  K[{slot[v]}] = k{v};" for v in used_by_step]

    def step_name(i: int) -> str:
        if values[i].const:
            if values[i].op == "num":
                return _expr(values[i], step_name, arithmetic.sine)
            return f"K[{slot[i]}]"
        return f"v{i}"

    body = _step_lines(values, step_name, arithmetic.sine)
    body += [f"  res{r}[{k}] = {step_name(v)};" for r, k, v in outputs]
    nx, na, nd, nc = n_in
    nk = max(1, len(used_by_step))
    name = step.name()
    return _prelude(lanes, arithmetic.sine) + f"""
/* run constants of the step ({len(used_by_step)} values) */
static void casadi_pre(const casadi_real* arg3, casadi_real* K, casadi_real* memo) {{
{chr(10).join(pre)}
}}

static void casadi_step(const casadi_real* arg0, const casadi_real* arg1,
                        const casadi_real* arg2, const casadi_real* K,
                        casadi_real* res0, casadi_real* res1, casadi_real* memo) {{
{chr(10).join(body)}
}}

int {name}_lanes(const casadi_real* x0, const casadi_real* a0, const double* D,
                 const casadi_real* c, casadi_real* x, casadi_real* a, casadi_int n_steps,
                 int shared) {{
  casadi_real xa[{nx}], xb[{nx}], aa[{na}], ab[{na}], K[{nk}], memo[{2 * max(1, n_sines)}];
  casadi_real dv[{nd}];
  casadi_real *xi = xa, *xo = xb, *ai = aa, *ao = ab, *t;
  casadi_int j;
  int i;
  for (i=0; i<{nx}; ++i) xa[i] = x0[i];
  for (i=0; i<{na}; ++i) aa[i] = a0[i];
  for (i=0; i<{2 * max(1, n_sines)}; ++i) memo[i] = casadi_vset(NAN);
  casadi_pre(c, K, memo);
  for (j=0; j<n_steps; ++j) {{
    const casadi_real* d;
    if (shared) {{  /* one road for all lanes: (n_steps, nd) doubles */
      for (i=0; i<{nd}; ++i) dv[i] = casadi_vset(D[j*{nd} + i]);
      d = dv;
    }} else {{
      d = (const casadi_real*)D + j*{nd};
    }}
    casadi_step(xi, ai, d, K, xo, ao, memo);
    t = xi; xi = xo; xo = t;
    t = ai; ai = ao; ao = t;
  }}
  for (i=0; i<{nx}; ++i) x[i] = xi[i];
  for (i=0; i<{na}; ++i) a[i] = ai[i];
  return 0;
}}
"""


def _step_lines(values: list[_Value], name, sine: str) -> list[str]:
    """C lines of the varying values; libm sines batched until one is needed.

    The sines whose arguments are ready (the five actuators' of one RK
    stage) go into one out-of-line call, so the vector registers are saved
    once per batch instead of once per sine.
    """
    lines: list[str] = []
    pending: list[int] = []
    batches = site = 0

    def flush() -> None:
        nonlocal batches, site
        if not pending:
            return
        b, n = batches, len(pending)
        batches += 1
        lines.append(f"  casadi_real sx{b}[{n}], sr{b}[{n}];")
        lines.extend(f"  sx{b}[{j}] = {name(values[i].args[0])};" for j, i in enumerate(pending))
        lines.append(f"  casadi_vsin_n({n}, sx{b}, sr{b}, memo + {2 * site});")
        site += n
        lines.extend(f"  const casadi_real v{i} = sr{b}[{j}];" for j, i in enumerate(pending))
        pending.clear()

    todo = [i for i, v in enumerate(values) if not v.const]
    while todo:  # one round per batch of sines: what does not wait for them goes first
        waiting: set[int] = set()
        later = []
        for i in todo:
            v = values[i]
            if any(a in waiting for a in v.args):
                waiting.add(i)
                later.append(i)
            elif v.op == "sin" and sine == "libm":
                pending.append(i)
                waiting.add(i)
            else:
                lines.append(f"  const casadi_real v{i} = {_expr(v, name, sine)};")
        flush()
        todo = later
    return lines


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
