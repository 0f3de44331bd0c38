"""Generate C code for a CasADi Function, compile it with gcc and load it back.

Compiled libraries are cached on disk under a key made of the CasADi
version, the generated source, the compiler and its flags, so a second run
loads the library without compiling. A library is never rebuilt in place
(``dlopen`` caches by path): a changed source gets a new file name. Without
a C compiler the Function is returned as it is (CasADi's virtual machine)
with a warning.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

__all__ = ["CompileOptions", "compile_function", "library_path", "generate_source", "cache_dir",
           "CompilerWarning", "DEFAULT_FLAGS", "STRICT_FLAGS"]

DEFAULT_FLAGS = ("-O3", "-std=gnu89", "-fno-math-errno", "-fno-semantic-interposition",
                 "-fPIC", "-shared")
"""gcc flags, each measured in docs/performance.md and docs/fuzzy.md:

- ``-std=gnu89`` makes CasADi's generated code use its own branch-free
  fmin/fmax instead of libm's (docs/performance.md);
- ``-fno-semantic-interposition``: those helpers are global functions, which
  in a ``-fPIC`` library gcc would otherwise call through the PLT instead of
  inlining them as one ``minsd``/``maxsd``;
- ``-fno-math-errno`` lets gcc inline ``sqrt`` as one instruction (it only
  stops libm from setting ``errno``; results, NaN included, are unchanged).
"""
STRICT_FLAGS = DEFAULT_FLAGS + ("-Wall", "-Werror", "-Wno-unused-but-set-variable")
"""The defaults with warnings as errors (used by the tests; CasADi's own map
wrapper sets a scratch pointer it never reads, hence the one exception)."""


class CompilerWarning(UserWarning):
    """No C compiler: falling back to CasADi's virtual machine."""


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
    """

    compiler: str = os.environ.get("CC", "gcc")
    flags: tuple[str, ...] = DEFAULT_FLAGS
    cache: Path | None = None
    enabled: bool = True


def cache_dir() -> Path:
    """Directory for compiled libraries: ``$ABCF_CACHE_DIR`` or ``~/.cache/abcf-suspension``."""
    env = os.environ.get("ABCF_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "abcf-suspension"


def _compiler_id(compiler: str) -> str:
    try:
        out = subprocess.run([compiler, "--version"], capture_output=True, text=True, timeout=30)
        return out.stdout.splitlines()[0] if out.stdout else compiler
    except (OSError, subprocess.SubprocessError):
        return compiler


def generate_source(f: ca.Function) -> str:
    """The C source CasADi generates for ``f`` (its name is the C entry point)."""
    cgen = ca.CodeGenerator(f"{f.name()}.c", {"with_header": False})
    cgen.add(f)
    return cgen.dump()


def _library_name(f: ca.Function, source: str, options: CompileOptions) -> str:
    key = hashlib.sha256(b"\0".join([
        ca.__version__.encode(), source.encode(), _compiler_id(options.compiler).encode(),
        " ".join(options.flags).encode()])).hexdigest()[:16]
    return f"{f.name()}_{key}.so"


def library_path(f: ca.Function, options: CompileOptions | None = None) -> Path:
    """Where :func:`compile_function` keeps (or will keep) the library of ``f``.

    The name is ``{function name}_{hash}.so`` with a hash of the CasADi
    version, the generated source, the compiler's version line and the flags.
    """
    options = options or CompileOptions()
    return (options.cache or cache_dir()) / _library_name(f, generate_source(f), options)


def compile_function(f: ca.Function, options: CompileOptions | None = None) -> ca.Function:
    """Return ``f`` compiled to a shared library and loaded with ``casadi.external``.

    Parameters
    ----------
    f : casadi.Function
        The function to generate. Its name becomes the C symbol, so it must
        not clash with libc (never call it ``step``).
    options : CompileOptions, optional

    Returns
    -------
    casadi.Function
        The external function, or ``f`` itself (with a
        :class:`CompilerWarning`) when no compiler is available or
        compilation is disabled.

    Raises
    ------
    RuntimeError
        When the compiler fails (its messages are included).
    """
    options = options or CompileOptions()
    if not options.enabled:
        return f
    if shutil.which(options.compiler) is None:
        warnings.warn(
            f"C compiler {options.compiler!r} not found: using CasADi's virtual machine "
            "(several times slower). Install gcc to get the compiled path.",
            CompilerWarning,
            stacklevel=2,
        )
        return f
    directory = options.cache or cache_dir()
    directory.mkdir(parents=True, exist_ok=True)
    source = generate_source(f)
    lib = directory / _library_name(f, source, options)
    if not lib.exists():
        with tempfile.TemporaryDirectory(dir=directory) as tmp:
            c_path = Path(tmp) / f"{f.name()}.c"
            c_path.write_text(source)
            tmp_lib = Path(tmp) / lib.name
            cmd = [options.compiler, *options.flags, str(c_path), "-o", str(tmp_lib), "-lm"]
            res = subprocess.run(cmd, capture_output=True, text=True)
            if res.returncode != 0:
                raise RuntimeError(
                    f"compiling generated code failed ({' '.join(cmd)}):\n{res.stderr[-2000:]}"
                )
            os.replace(tmp_lib, lib)  # atomic: another process sees all or nothing
    return ca.external(f.name(), str(lib))
