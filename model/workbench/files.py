"""Result files written atomically (JSON, CSV, MATLAB ``.mat``).

Every writer writes to a temporary file in the target folder and renames it
into place, so a reader (or a run killed half-way) never sees a partial file.
Before writing, the free space of the folder's file system is checked against
the file's size; a file that does not fit, or whose write fails for want of
space, raises :class:`model.workbench.errors.DiskFullError` (one line naming
the file, the space it needs and the space free), with the temporary file removed and
the file it would have replaced untouched. Files are read through
:mod:`model.workbench.reading`.
"""

from __future__ import annotations

import csv
import errno
import hashlib
import io
import json
import math
import os
import platform
import tempfile
from importlib import metadata
from json.encoder import encode_basestring_ascii as _encode_string
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from model.workbench.errors import DiskFullError
from model.workbench.memory import format_bytes

__all__ = ["atomic_write_bytes", "stage_bytes", "free_space", "file_digest", "write_json", "write_csv",
           "write_mat", "package_versions", "jsonable", "json_bytes", "csv_bytes", "mat_bytes"]


def _umask() -> int:
    """The process's file-creation mask, read from ``/proc/self/status`` (Linux).

    ``os.umask`` can only be read by setting it, which would race with other
    threads creating files; where ``/proc`` does not say, 0o022 is assumed.
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    return 0o022


_NO_SPACE = (errno.ENOSPC, errno.EDQUOT)
"""The errors of a write that found its file system full (or its quota used up)."""


def _statvfs(folder: str | Path) -> tuple[int, int] | None:
    """(free bytes for an unprivileged writer, block size) of ``folder``'s file system, or
    None where it does not say (no ``statvfs``, an error, zero blocks as pseudo file
    systems report)."""
    try:
        st = os.statvfs(folder)
    except (OSError, AttributeError):
        return None
    if st.f_blocks <= 0 or st.f_frsize <= 0:
        return None
    return int(st.f_bavail) * int(st.f_frsize), int(st.f_frsize)


def free_space(folder: str | Path) -> int | None:
    """Bytes an unprivileged writer may still use on the file system of ``folder``.

    Parameters
    ----------
    folder : str or pathlib.Path
        An existing folder.

    Returns
    -------
    int or None
        ``f_bavail * f_frsize`` of ``os.statvfs`` [bytes]; None where the file
        system does not say (no ``statvfs``, an error, or a size of zero
        blocks, as pseudo file systems report).
    """
    got = _statvfs(folder)
    return None if got is None else got[0]


def _disk_full(path: Path, need: int, free: int | None, code: int = errno.ENOSPC) -> DiskFullError:
    room = "" if free is None else f", {format_bytes(free)} free"
    return DiskFullError(code, f"no space left on device for {path} (needs {format_bytes(need)}"
                               f"{room}): nothing was written or replaced", str(path))


def _check_space(path: Path, size: int) -> None:
    """Refuse a file of ``size`` bytes that its folder's file system has no room for: its
    blocks and one more (the folder's entry) must be free."""
    got = _statvfs(path.parent)
    if got is not None:
        need = (-(-size // got[1]) + 1) * got[1]
        if need > got[0]:
            raise _disk_full(path, need, got[0])


def stage_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to a temporary file beside ``path`` (synced, ordinary file mode).

    The caller renames it onto ``path`` (``os.replace``) or removes it; this
    is the first half of :func:`atomic_write_bytes`, for writers that must
    have several files ready before replacing any (a result set). The free
    space is checked first; for want of space nothing is left behind
    (see Raises).

    Parameters
    ----------
    path : str or pathlib.Path
        The file (its folder is created if missing).
    data : bytes
        The content.

    Returns
    -------
    pathlib.Path
        The temporary file, ``.{name}.*.tmp`` in the folder of ``path``.

    Raises
    ------
    model.workbench.errors.DiskFullError
        The file system has less free space than ``data`` needs, or the write
        failed for want of space (``ENOSPC``, ``EDQUOT``): one line naming
        ``path``; the temporary file is removed, ``path`` untouched.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        if exc.errno in _NO_SPACE:
            raise _disk_full(path, len(data), None, exc.errno) from None
        raise
    _check_space(path, len(data))
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        if exc.errno in _NO_SPACE:
            raise _disk_full(path, len(data), free_space(path.parent), exc.errno) from None
        raise
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; results are ordinary files
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError) and exc.errno in _NO_SPACE:
            raise _disk_full(path, len(data), free_space(path.parent), exc.errno) from None
        raise
    return Path(tmp)


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and ``os.replace``.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (its folder is created if missing).
    data : bytes
        The content.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    tmp = stage_bytes(path, data)
    try:
        os.replace(tmp, path)
    except BaseException:
        if tmp.exists():
            tmp.unlink()
        raise
    return path


def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's content, read in 1 MiB blocks.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    str
        The digest in hexadecimal.
    """
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _float(v: float) -> Any:
    return v if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))


def _list(items: Any) -> list:
    """:func:`jsonable` of each element, plain numbers and strings without a call each."""
    out = []
    append = out.append
    for v in items:
        t = type(v)
        if t is float:
            append(v if v - v == 0.0 else _float(v))  # v - v is 0.0 exactly when v is finite
        elif t is str or t is int or t is bool or v is None:
            append(v)
        elif t is list:
            append(_list(v))
        else:
            append(jsonable(v))
    return out


def jsonable(obj: Any) -> Any:
    """Convert NumPy scalars/arrays and non-finite floats into plain JSON values.

    ``inf`` and ``nan`` become the strings ``"inf"``, ``"-inf"`` and ``"nan"``
    (JSON has no such numbers).

    Parameters
    ----------
    obj : object
        A value, nested dicts, lists and tuples included; paths become strings.

    Returns
    -------
    object
        The same structure in plain Python values (dict keys as strings, tuples as lists).

    Notes
    -----
    Plain values (``str``, ``int``, ``bool``, ``None`` and finite ``float``)
    are taken without a call each, and a float or integer array with only
    finite values is ``ndarray.tolist()`` as it is: the same values as the
    element-by-element conversion, an order of magnitude faster on the large
    lists of a checkpoint.
    """
    t = type(obj)
    if t is float:
        return obj if obj - obj == 0.0 else _float(obj)
    if t is str or t is int or t is bool or obj is None:
        return obj
    if t is list or t is tuple:
        return _list(obj)
    if t is dict or isinstance(obj, Mapping):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return _list(obj)
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind in "iub" or (obj.dtype.kind == "f" and bool(np.isfinite(obj).all())):
            return obj.tolist()  # Python ints, bools or finite floats, nested as jsonable's
        return jsonable(obj.tolist())
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return _float(float(obj))
    if isinstance(obj, Path):
        return str(obj)
    return obj


class _NotPlain(Exception):
    """A value :func:`_indented` leaves to :func:`json.dumps`."""


def _number_list(items: Any) -> bool:
    for v in items:
        t = type(v)
        if not (t is int or (t is float and v - v == 0.0)):
            return False
    return True


def _emit(obj: Any, level: int, out: list) -> None:
    t = type(obj)
    if t is str:
        out.append(_encode_string(obj))
    elif obj is None:
        out.append("null")
    elif obj is True:
        out.append("true")
    elif obj is False:
        out.append("false")
    elif t is int:
        out.append(int.__repr__(obj))
    elif t is float:
        if obj - obj != 0.0:
            raise _NotPlain  # json.dumps raises its own ValueError (allow_nan=False)
        out.append(float.__repr__(obj))
    elif t is list or t is tuple:
        if not obj:
            out.append("[]")
            return
        inner = "\n" + "  " * (level + 1)
        if _number_list(obj):
            out.append("[" + inner + ("," + inner).join(map(repr, obj)) + "\n"
                       + "  " * level + "]")
            return
        out.append("[")
        sep = inner
        for v in obj:
            out.append(sep)
            sep = "," + inner
            _emit(v, level + 1, out)
        out.append("\n" + "  " * level + "]")
    elif t is dict:
        if not obj:
            out.append("{}")
            return
        inner = "\n" + "  " * (level + 1)
        sep = "{" + inner
        for k, v in obj.items():
            if type(k) is not str:
                raise _NotPlain
            out.append(sep)
            sep = "," + inner
            out.append(_encode_string(k))
            out.append(": ")
            _emit(v, level + 1, out)
        out.append("\n" + "  " * level + "}")
    else:
        raise _NotPlain


def _indented(data: Any) -> str:
    """``json.dumps(data, indent=2, allow_nan=False)``, character for character.

    The standard library's encoder is pure Python once ``indent`` is given;
    this writes the same text with a list of numbers joined in one step (the
    bulk of a checkpoint). Anything but plain JSON values (what
    :func:`jsonable` returns) is left to :func:`json.dumps`.
    """
    out: list = []
    try:
        _emit(data, 0, out)
    except (_NotPlain, RecursionError):
        return json.dumps(data, indent=2, allow_nan=False)
    return "".join(out)


def json_bytes(data: Any) -> bytes:
    """``data`` as indented JSON (the content :func:`write_json` writes).

    Parameters
    ----------
    data : object
        Any value :func:`jsonable` converts: dicts, lists, numbers, strings, NumPy arrays.

    Returns
    -------
    bytes
        The text of ``json.dumps(jsonable(data), indent=2, allow_nan=False)``
        plus a newline, written by :func:`_indented` (faster, the same bytes).
    """
    return (_indented(jsonable(data)) + "\n").encode()


def write_json(path: str | Path, data: Any) -> Path:
    """Write ``data`` as indented JSON, atomically.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (its folder is created if missing).
    data : object
        Any value :func:`jsonable` converts: dicts, lists, numbers, strings, NumPy arrays.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    return atomic_write_bytes(path, json_bytes(data))


def write_csv(path: str | Path, columns: Mapping[str, Sequence[float]]) -> Path:
    """Write equal-length columns with a header row, atomically (full precision).

    Parameters
    ----------
    path : str or pathlib.Path
        The file (its folder is created if missing).
    columns : mapping of str to sequence of float
        Column name to values, all of one length.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    return atomic_write_bytes(path, csv_bytes(columns))


def csv_bytes(columns: Mapping[str, Sequence[float]]) -> bytes:
    """Equal-length columns with a header row as CSV (the content :func:`write_csv` writes).

    Parameters
    ----------
    columns : mapping of str to sequence of float
        Column name to values, all of one length.

    Returns
    -------
    bytes
        The CSV text, every value as ``repr(float)``.
    """
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(names)
    for row in data:
        writer.writerow([repr(float(v)) for v in row])
    return buf.getvalue().encode()


def write_mat(path: str | Path, variables: Mapping[str, Any]) -> Path:
    """Write a MATLAB ``.mat`` (v5) file atomically with ``scipy.io.savemat``.

    Parameters
    ----------
    path : str or pathlib.Path
        The file (its folder is created if missing).
    variables : mapping of str to array_like
        Variable name to value (1-D arrays are written as columns).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    return atomic_write_bytes(path, mat_bytes(variables))


def mat_bytes(variables: Mapping[str, Any]) -> bytes:
    """A MATLAB ``.mat`` (v5) file's content (what :func:`write_mat` writes).

    Parameters
    ----------
    variables : mapping of str to array_like
        Variable name to value (1-D arrays are written as columns).

    Returns
    -------
    bytes
        The compressed file.
    """
    from scipy.io import savemat
    buf = io.BytesIO()
    savemat(buf, dict(variables), do_compression=True, oned_as="column")
    return buf.getvalue()


def package_versions() -> dict[str, str]:
    """Versions of Python and of the packages that shape the results.

    Returns
    -------
    dict of str to str
        ``python``, ``platform`` and each package's version (``"not installed"`` if absent).
    """
    out = {"python": platform.python_version(), "platform": platform.platform()}
    for name in ("abcf-suspension", "casadi", "numpy", "scipy", "control", "matplotlib"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out
