"""Generate C code for a CasADi Function, compile it with gcc and load it back.

Compiled libraries are cached on disk under a key made of the CasADi
version, the generated source, the compiler and its flags, so a second run
loads the library without compiling. A library is never rebuilt in place
(``dlopen`` caches by path): a changed source gets a new file name. Beside
each library a record (``{name}.so.sha256.json``) keeps its size and SHA-256
at build time; a library that does not match it (truncated, emptied,
swapped) is rebuilt instead of loaded. Builds are made in a temporary folder
and renamed into place. When compiling is impossible (no compiler, a
compiler that fails, an unusable cache folder) the Function is returned as
it is (CasADi's virtual machine) with one warning.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from model.workbench.files import file_digest
from model.workbench.reading import parse_json, read_file_bytes

__all__ = ["CompileOptions", "compile_function", "library_path", "generate_source", "cache_dir",
           "CompilerWarning", "DEFAULT_FLAGS", "STRICT_FLAGS", "record_path", "library_problem",
           "clean_stale_builds", "RECORD_SUFFIX", "STALE_BUILD_AGE_S", "BUILD_TIMEOUT_S",
           "compile_source", "source_library_path", "SINE_POLYNOMIAL", "polynomial_sine_source",
           "SINE_HORNER", "SINE_RANGE2",
           "KERNELS", "SINES"]

DEFAULT_FLAGS = ("-O3", "-std=gnu89", "-fno-math-errno", "-fno-semantic-interposition",
                 "-ffp-contract=off", "-fPIC", "-shared")
"""gcc flags, each measured in docs/performance.md and docs/fuzzy.md:

- ``-std=gnu89`` makes CasADi's generated code use its own branch-free
  fmin/fmax instead of libm's (docs/performance.md);
- ``-fno-semantic-interposition``: those helpers are global functions, which
  in a ``-fPIC`` library gcc would otherwise call through the PLT instead of
  inlining them as one ``minsd``/``maxsd``;
- ``-fno-math-errno`` lets gcc inline ``sqrt`` as one instruction (it only
  stops libm from setting ``errno``; results, NaN included, are unchanged);
- ``-ffp-contract=off``: no ``a*b+c`` is fused into one FMA (none is on the
  baseline x86-64 anyway), so the scalar and the vectorised kernels
  (:mod:`model.compute.simd`, built for AVX2/AVX-512 which have FMA) round alike.
"""
STRICT_FLAGS = DEFAULT_FLAGS + ("-Wall", "-Werror", "-Wno-unused-but-set-variable")
"""The defaults with warnings as errors (used by the tests; CasADi's own map
wrapper sets a scratch pointer it never reads, hence the one exception)."""


RECORD_SUFFIX = ".sha256.json"
"""Suffix of the record written beside each cached library (its size and SHA-256)."""
BUILD_TIMEOUT_S = 1200.0
"""A compiler still running after this [s] is given up (fallback to the virtual machine)."""
STALE_BUILD_AGE_S = 600.0
"""Temporary build folders older than this [s] are leftovers of killed builds."""


class CompilerWarning(UserWarning):
    """Compilation impossible (no compiler, a failing compiler, an unusable cache)
    or a damaged cached library: falling back to CasADi's virtual machine, or
    rebuilding."""


@dataclass(frozen=True)
class CompileOptions:
    """How to compile generated code.

    Parameters
    ----------
    compiler : str
        C compiler command (``$CC`` or ``gcc`` by default).
    flags : tuple of str
        Compiler flags.
    cache : pathlib.Path or None
        Cache directory; ``None`` uses :func:`cache_dir`.
    enabled : bool
        ``False`` skips compilation and returns the virtual-machine Function.
    fallback : bool
        When the compiler fails: ``True`` warns and returns the
        virtual-machine Function, ``False`` raises ``RuntimeError`` with the
        compiler's messages (the tests of warning-free code use it).
    kernel : {"auto", "simd", "scalar"}
        Batches of cost runs (:class:`model.compute.batch.BatchCostRunner`): the
        vectorised kernel of :mod:`model.compute.simd` (``"simd"``, an error if this
        CPU has no AVX2 nor AVX-512), the scalar one (``"scalar"``), or the
        vectorised one when the CPU has it, else scalar (``"auto"``). Both
        give the same numbers to the last bit.
    sine : {"libm", "polynomial"}
        ``sin`` in the generated code: libm's (the default), or
        :data:`SINE_POLYNOMIAL`, a degree-21 odd polynomial exact to about an
        ulp on [-1.6, 1.6] (the friction law's range is [-pi/2, pi/2]; libm's
        sine outside), in both kernels.
        It changes the model's arithmetic at the last-bit level (training
        costs move by about 1e-11; the seed-0 centres, measured, do not),
        hence an option, not the default.
    reciprocals : bool
        In batches of cost runs (both kernels, :mod:`model.compute.kernel_source`):
        divisions by run constants (masses, the pressure scale, ...) become
        multiplications by reciprocals computed once per run. A last-bit
        change of the model's arithmetic like ``sine``, hence off by default.
    """

    compiler: str = os.environ.get("CC", "gcc")
    flags: tuple[str, ...] = DEFAULT_FLAGS
    cache: Path | None = None
    enabled: bool = True
    fallback: bool = True
    kernel: str = "auto"
    sine: str = "libm"
    reciprocals: bool = False

    def __post_init__(self) -> None:
        if self.kernel not in KERNELS:
            raise ValueError(f"kernel must be one of {', '.join(KERNELS)}, got {self.kernel!r}")
        if self.sine not in SINES:
            raise ValueError(f"sine must be one of {', '.join(SINES)}, got {self.sine!r}")


KERNELS = ("auto", "simd", "scalar")
"""Choices of :attr:`CompileOptions.kernel`."""
SINES = ("libm", "polynomial")
"""Choices of :attr:`CompileOptions.sine`."""


def _sine_coefficients() -> list[str]:
    from math import factorial
    return [repr((-1.0) ** k / factorial(2 * k + 1)) for k in range(1, 11)]


SINE_RANGE2 = 2.56
"""The polynomial sine is used where ``x^2 <= SINE_RANGE2`` (|x| <= 1.6, the
friction law's arguments being within pi/2); elsewhere, and for NaN, libm's."""
SINE_HORNER = (
    f"  p = {_sine_coefficients()[-1]};\n"
    + "".join(f"  p = p*x2 + {c};\n" for c in reversed(_sine_coefficients()[:-1])))
"""The Horner steps of the polynomial in ``x2 = x*x`` (the same text in both kernels)."""
SINE_POLYNOMIAL = (
    "\n/* sin(x) for |x| <= 1.6: Taylor to degree 21 (truncation < 2e-18), Horner in x^2 */\n"
    "static casadi_real casadi_sinpoly(casadi_real x) {\n"
    "  casadi_real x2 = x*x, p;\n"
    f"  if (!(x2 <= {SINE_RANGE2!r})) return sin(x);\n"
    + SINE_HORNER + "  return x + (x*x2)*p;\n}\n")
"""C of the polynomial sine (:attr:`CompileOptions.sine`) for scalar code; the
vectorised kernel (:mod:`model.compute.kernel_source`) evaluates :data:`SINE_HORNER`
on every lane and libm's sine on the lanes out of range, so both kernels
round alike."""


def polynomial_sine_source(source: str) -> str:
    """``source`` with every ``sin(`` call replaced by :data:`SINE_POLYNOMIAL`'s.

    Parameters
    ----------
    source : str
        C source generated by CasADi (:func:`generate_source`).

    Returns
    -------
    str
        The source with ``casadi_sinpoly`` defined and called.

    Raises
    ------
    ValueError
        For a source without ``#include <math.h>``.
    """
    head = "#include <math.h>\n"
    if head not in source:
        raise ValueError("generated source without '#include <math.h>'")
    body = source.replace("=sin(", "=casadi_sinpoly(")
    define = "#ifndef casadi_real\n#define casadi_real double\n#endif\n"
    return body.replace(head, head + define + SINE_POLYNOMIAL, 1)


def cache_dir() -> Path:
    """Directory for compiled libraries.

    Returns
    -------
    pathlib.Path
        ``$ABCF_CACHE_DIR``, or ``~/.cache/abcf-suspension``.
    """
    env = os.environ.get("ABCF_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "abcf-suspension"


def _compiler_id(compiler: str) -> str:
    try:
        out = subprocess.run([compiler, "--version"], capture_output=True, text=True, timeout=30)
        return out.stdout.splitlines()[0] if out.stdout else compiler
    except (OSError, subprocess.SubprocessError):
        return compiler


def generate_source(f: ca.Function) -> str:
    """The C source CasADi generates for a function.

    Parameters
    ----------
    f : casadi.Function
        The function; its name is the C entry point.

    Returns
    -------
    str
        The C source, without header.
    """
    cgen = ca.CodeGenerator(f"{f.name()}.c", {"with_header": False})
    cgen.add(f)
    return cgen.dump()


def _library_name(name: str, source: str, options: CompileOptions,
                  flags: tuple[str, ...] | None = None) -> str:
    flags = options.flags if flags is None else flags
    key = hashlib.sha256(b"\0".join([
        ca.__version__.encode(), source.encode(), _compiler_id(options.compiler).encode(),
        " ".join(flags).encode()])).hexdigest()[:16]
    return f"{name}_{key}.so"


def _source(f: ca.Function, options: CompileOptions) -> str:
    source = generate_source(f)
    return polynomial_sine_source(source) if options.sine == "polynomial" else source


def source_library_path(name: str, source: str, options: CompileOptions | None = None,
                        flags: tuple[str, ...] | None = None) -> Path:
    """Where :func:`compile_source` keeps the library of ``source``.

    Parameters
    ----------
    name : str
        Stem of the library name.
    source : str
        The C source.
    options : CompileOptions, optional
        Compiler and cache (default :class:`CompileOptions`).
    flags : tuple of str, optional
        Compiler flags instead of ``options.flags``.

    Returns
    -------
    pathlib.Path
        ``{cache}/{name}_{hash}.so``.
    """
    options = options or CompileOptions()
    return (options.cache or cache_dir()) / _library_name(name, source, options, flags)


def library_path(f: ca.Function, options: CompileOptions | None = None) -> Path:
    """Where :func:`compile_function` keeps (or will keep) the library of ``f``.

    The name is ``{function name}_{hash}.so`` with a hash of the CasADi
    version, the generated source, the compiler's version line and the flags.

    Parameters
    ----------
    f : casadi.Function
        The function.
    options : CompileOptions, optional
        Compiler, flags, sine and cache (default :class:`CompileOptions`).

    Returns
    -------
    pathlib.Path
        The library's path in the cache.
    """
    options = options or CompileOptions()
    return source_library_path(f.name(), _source(f, options), options)


def _warn(message: str) -> None:
    warnings.warn(message, CompilerWarning, stacklevel=3)


def record_path(lib: Path) -> Path:
    """The sidecar file beside a cached library: its size and SHA-256 at build time.

    Parameters
    ----------
    lib : pathlib.Path
        A library of the cache (:func:`library_path`).

    Returns
    -------
    pathlib.Path
        The library's path with :data:`RECORD_SUFFIX` appended.
    """
    return lib.with_name(lib.name + RECORD_SUFFIX)


MAX_RECORD_BYTES = 4096
"""Largest record of a compiled library read (a few dozen bytes of JSON)."""


def library_problem(lib: Path) -> str | None:
    """Why the cached library ``lib`` must not be loaded, or ``None`` if it is sound.

    The library is sound when it exists and its size and SHA-256 equal those
    recorded beside it at build time (:func:`record_path`). The record is read
    by :func:`model.workbench.reading.read_file_bytes`: a pipe, device, link
    loop, oversized or deeply nested file in its place is a damaged record
    (the library is rebuilt), never waited on. A truncated,
    emptied or swapped library would otherwise crash the process on load (a
    bus error) or load the wrong code.

    Parameters
    ----------
    lib : pathlib.Path
        A library of the cache (:func:`library_path`).

    Returns
    -------
    str or None
        ``"missing"``, another one-line reason, or ``None``.
    """
    if not lib.is_file():
        return "missing"
    try:
        raw = read_file_bytes(record_path(lib), "compile-cache record", MAX_RECORD_BYTES,
                              missing_ok=True)
        if raw is None:
            return "no record of its size and digest, built by an older version or damaged"
        record = parse_json(raw, "compile-cache record", record_path(lib))
        size, digest = record["bytes"], record["sha256"]
        if type(size) is not int or not isinstance(digest, str):
            raise TypeError("bytes must be an integer and sha256 a string")
    except (ValueError, TypeError, KeyError):
        return "its record of size and digest is damaged"
    actual = lib.stat().st_size
    if actual != size:
        return f"{actual} bytes, {size} recorded at build"
    if file_digest(lib) != digest:
        return "its SHA-256 differs from the one recorded at build"
    return None


def clean_stale_builds(directory: Path, age_s: float = STALE_BUILD_AGE_S) -> list[Path]:
    """Remove the temporary build folders (``tmp*``) of killed builds.

    Only folders older than ``age_s`` are removed, so a build under way in
    another process is not disturbed.

    Parameters
    ----------
    directory : pathlib.Path
        The cache folder.
    age_s : float
        Least age of a folder removed [s] (default :data:`STALE_BUILD_AGE_S`).

    Returns
    -------
    list of pathlib.Path
        The folders removed.
    """
    removed = []
    now = time.time()
    try:
        entries = list(directory.glob("tmp*"))
    except OSError:
        return removed
    for entry in entries:
        try:
            if entry.is_dir() and not entry.is_symlink() and now - entry.stat().st_mtime > age_s:
                shutil.rmtree(entry, ignore_errors=True)
                removed.append(entry)
        except OSError:
            continue
    return removed


def _build(name: str, source: str, lib: Path, options: CompileOptions,
           flags: tuple[str, ...]) -> str | None:
    """Compile into a temporary folder, record size and digest, rename into place.

    Returns ``None`` on success, else why the build failed (one line).
    """
    directory = lib.parent
    with tempfile.TemporaryDirectory(dir=directory) as tmp:
        c_path = Path(tmp) / f"{name}.c"
        c_path.write_text(source)
        tmp_lib = Path(tmp) / lib.name
        # relative names, run in the build folder: the library does not embed the
        # temporary path, so two builds of one source give the same bytes
        cmd = [options.compiler, *flags, c_path.name, "-o", tmp_lib.name, "-lm"]
        try:
            res = subprocess.run(cmd, capture_output=True, text=True, timeout=BUILD_TIMEOUT_S,
                                 cwd=tmp)
        except OSError as exc:
            return f"{options.compiler!r} could not be run: {exc.strerror or exc}"
        except subprocess.TimeoutExpired:
            return f"{options.compiler!r} did not finish within {BUILD_TIMEOUT_S:g} s"
        if res.returncode != 0 or not tmp_lib.is_file() or tmp_lib.stat().st_size == 0:
            if not options.fallback:
                raise RuntimeError(f"compiling generated code failed ({' '.join(cmd)}):\n"
                                   f"{res.stderr[-2000:]}")
            lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
            why = f": {lines[-1].strip()[:200]}" if lines else ""
            return f"{options.compiler!r} failed (exit code {res.returncode}){why}"
        record = {"bytes": tmp_lib.stat().st_size, "sha256": file_digest(tmp_lib)}
        tmp_record = Path(tmp) / record_path(lib).name
        tmp_record.write_text(json.dumps(record) + "\n")
        # the record first, then the library: each rename is atomic, and a
        # library whose record does not match is rebuilt, never loaded
        os.replace(tmp_record, record_path(lib))
        os.replace(tmp_lib, lib)
    return None


def compile_source(name: str, source: str, options: CompileOptions | None = None,
                   flags: tuple[str, ...] | None = None) -> Path | None:
    """Compile C ``source`` into the checked cache; the library's path, or ``None``.

    The library is ``{name}_{hash}.so`` (:func:`source_library_path`); a
    cached one is loaded only when its size and SHA-256 match the record
    written at build time, else it is rebuilt (one :class:`CompilerWarning`).
    ``None`` (with one :class:`CompilerWarning`) means compiling is
    impossible: no compiler, a failing compiler, an unusable cache folder;
    the caller then falls back (the virtual machine, or the scalar kernel).

    Parameters
    ----------
    name : str
        Stem of the library name (and of the C file).
    source : str
        The C source.
    options : CompileOptions, optional
        Compiler, cache and fallback (``enabled`` is not consulted).
    flags : tuple of str, optional
        Compiler flags instead of ``options.flags`` (a vector build adds its
        instruction set); they are part of the hash.

    Returns
    -------
    pathlib.Path or None
        The checked library, or ``None`` when compiling is impossible.

    Raises
    ------
    RuntimeError
        When the compiler fails and ``options.fallback`` is ``False``.
    """
    options = options or CompileOptions()
    flags = options.flags if flags is None else tuple(flags)
    if shutil.which(options.compiler) is None:
        _warn(f"C compiler {options.compiler!r} not found: using CasADi's virtual machine "
              "(several times slower). Install gcc to get the compiled path.")
        return None
    directory = options.cache or cache_dir()
    lib = directory / _library_name(name, source, options, flags)
    try:
        if directory.exists() and not directory.is_dir():
            raise NotADirectoryError(errno.ENOTDIR, "a file, not a folder")
        directory.mkdir(parents=True, exist_ok=True)
        if not directory.is_dir() or not os.access(directory, os.W_OK | os.X_OK):
            raise PermissionError(errno.EACCES, "not a writable folder")
        clean_stale_builds(directory)
        problem = library_problem(lib)
        if problem is not None:
            if problem != "missing":
                _warn(f"cached library {lib} is damaged ({problem}): rebuilding it")
            failure = _build(name, source, lib, options, flags)
            if failure is not None:
                _warn(f"compiling generated code failed, {failure}: using CasADi's virtual "
                      "machine (several times slower)")
                return None
    except OSError as exc:
        _warn(f"compile cache {directory} is unusable ({exc.strerror or exc}): using "
              "CasADi's virtual machine (several times slower); set ABCF_CACHE_DIR to a "
              "writable folder")
        return None
    return lib


def compile_function(f: ca.Function, options: CompileOptions | None = None) -> ca.Function:
    """Return ``f`` compiled to a shared library and loaded with ``casadi.external``.

    The cached library is checked against the size and SHA-256 recorded at
    build time before it is loaded; a damaged one is rebuilt (one
    :class:`CompilerWarning`). Builds happen in a temporary folder of the
    cache and are renamed into place; temporary folders of killed builds
    (older than :data:`STALE_BUILD_AGE_S`) are removed.

    Parameters
    ----------
    f : casadi.Function
        The function to generate. Its name becomes the C symbol, so it must
        not clash with libc (never call it ``step``).
    options : CompileOptions, optional
        Compiler, flags, cache and fallback (default :class:`CompileOptions`).

    Returns
    -------
    casadi.Function
        The external function, or ``f`` itself (with one
        :class:`CompilerWarning`) when compilation is impossible: no
        compiler, a compiler that fails, an unusable cache folder, a library
        that does not load. ``CompileOptions(enabled=False)`` returns ``f``
        without a warning.

    Raises
    ------
    RuntimeError
        When the compiler fails and ``options.fallback`` is ``False`` (its
        messages are included).
    """
    options = options or CompileOptions()
    if not options.enabled:
        return f
    lib = compile_source(f.name(), _source(f, options), options)
    if lib is None:
        return f
    try:
        return ca.external(f.name(), str(lib))
    except RuntimeError as exc:
        lines = [ln for ln in str(exc).splitlines() if ln.strip()]
        why = lines[-1].strip()[:200] if lines else exc
        _warn(f"compiled library {lib} does not load ({why}): "
              "using CasADi's virtual machine (several times slower)")
        return f
