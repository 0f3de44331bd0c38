"""Files read bounded: a regular file only, at most a given size, JSON and TOML nested
at most so deep, fields checked before use.

Every file the workbench reads goes through :func:`read_file_bytes` (a
regular file only, opened without blocking, at most a given size) and, for
JSON and TOML, :func:`parse_json` / :func:`parse_toml` (nesting at most
:data:`MAX_NESTING` deep); :func:`require_field` checks a field's type before
use. Each refusal is one ``ValueError`` line naming the file (and the field).
The writers are in :mod:`model.workbench.files`.
"""

from __future__ import annotations

import errno
import json
import os
import re
import stat
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["MAX_CONFIG_BYTES", "MAX_NESTING", "read_file_bytes", "read_text_file", "decode_text",
           "read_json_file", "parse_json", "parse_toml", "nesting_depth", "check_nesting",
           "require_field", "json_kind"]


MAX_CONFIG_BYTES = 2**20
"""Largest configuration file read (1 MiB): a parameter file is a few hundred bytes,
and ``--config /dev/zero`` must not fill the memory."""

MAX_NESTING = 64
"""Deepest nesting of lists and tables (objects) read from a JSON or TOML file; the
workbench's files nest a few levels, and a deeper one would exhaust the parser's
recursion."""


def _size(limit: int) -> str:
    return f"{limit // 1024} KiB" if limit % 1024 == 0 else f"{limit} bytes"


def _file_kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a pipe"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def read_file_bytes(path: str | Path, what: str, limit: int = MAX_CONFIG_BYTES, *,
                    missing: str | None = None, missing_ok: bool = False) -> bytes | None:
    """The content of a regular file of at most ``limit`` bytes, or a one-line error naming it.

    The one reader of the workbench's files. The file is opened without
    blocking and checked on the open descriptor, so a pipe (FIFO), socket or
    device such as ``/dev/zero`` in its place is refused at once, never read
    or waited on; a symbolic-link loop, a folder, a larger file are refused too.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the messages (``"config file"``).
    limit : int
        Largest size read [bytes] (default :data:`MAX_CONFIG_BYTES`).
    missing : str, optional
        The message for a missing file (default ``"{what} {path} does not exist"``).
    missing_ok : bool
        Return ``None`` for a missing file instead of raising (a cache's miss).

    Returns
    -------
    bytes or None
        The content (``None``: missing, with ``missing_ok``).

    Raises
    ------
    ValueError
        If the file is missing, not a regular file, unreadable or larger than
        ``limit``; the message names ``what`` and the path.
    """
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | os.O_NOCTTY)
    except FileNotFoundError:
        if missing_ok:
            return None
        raise ValueError(missing or f"{what} {path} does not exist") from None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise ValueError(f"{what} {path} is a loop of symbolic links, not a file") from None
        if exc.errno == errno.ENXIO:  # a socket, or a FIFO for writing
            raise ValueError(f"{what} {path} is not a regular file (a socket or a pipe)"
                             ) from None
        if isinstance(exc, IsADirectoryError):
            raise ValueError(f"{what} {path} is a folder, not a file") from None
        raise ValueError(f"{what} {path} cannot be read: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise ValueError(f"{what} {path} is a folder, not a file")
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{what} {path} is not a regular file ({_file_kind(st.st_mode)})")
        if st.st_size > limit:
            raise ValueError(f"{what} {path} is {st.st_size} bytes, larger than {_size(limit)}: "
                             f"too large for a {what}")
        os.set_blocking(fd, True)
        with os.fdopen(fd, "rb", closefd=False) as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise ValueError(f"{what} {path} cannot be read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)
    if len(data) > limit:
        raise ValueError(f"{what} {path} is larger than {_size(limit)}: too large for a {what}")
    return data


def read_text_file(path: str | Path, what: str, limit: int = MAX_CONFIG_BYTES) -> str:
    """The UTF-8 text of a small regular file, or a one-line error naming it.

    Read by :func:`read_file_bytes` (at most ``limit`` bytes; a pipe, socket,
    device or folder refused at once); a UTF-8 byte-order mark is dropped.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the messages (``"config file"``).
    limit : int
        Largest size read [bytes] (default :data:`MAX_CONFIG_BYTES`).

    Returns
    -------
    str
        The file's text.

    Raises
    ------
    ValueError
        If the file is missing, not a regular file, unreadable, larger than
        ``limit`` or not UTF-8 text; the message names ``what`` and the path.
    """
    return decode_text(read_file_bytes(path, what, limit), what, path)


def decode_text(data: bytes, what: str, path: str | Path) -> str:
    """``data`` decoded as UTF-8 (a byte-order mark dropped), or a one-line error.

    Parameters
    ----------
    data : bytes
        A file's content.
    what : str
        What the file is, for the message.
    path : str or pathlib.Path
        The file, for the message.

    Returns
    -------
    str
        The text.

    Raises
    ------
    ValueError
        If ``data`` is not UTF-8, naming the file and the first bad byte.
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{what} {path} is not UTF-8 text (byte {exc.start}: "
                         f"{data[exc.start:exc.start + 1]!r})") from None
    return text[1:] if text.startswith("\ufeff") else text


_JSON_STRING = re.compile(rb'"(?:[^"\\]|\\.)*"', re.DOTALL)
_TOML_STRING = re.compile(rb'"""(?:[^\\]|\\.)*?"""|\'\'\'.*?\'\'\'|"(?:[^"\\\n]|\\.)*"|\'[^\'\n]*\'|#[^\n]*',
                          re.DOTALL)
_NOT_BRACKETS = bytes(c for c in range(256) if c not in b"[]{}")


def nesting_depth(text: str | bytes, toml: bool = False) -> int:
    """The deepest nesting of brackets (``[``, ``{``) outside strings in a JSON or TOML text.

    Parameters
    ----------
    text : str or bytes
        The document (bytes as UTF-8).
    toml : bool
        Skip TOML's strings (``'...'``, triple-quoted) and comments instead of JSON's strings.

    Returns
    -------
    int
        The largest number of brackets open at once (0 for a flat document); an
        upper bound of the parsed structure's depth.
    """
    data = text.encode("utf-8", "surrogatepass") if isinstance(text, str) else text
    brackets = (_TOML_STRING if toml else _JSON_STRING).sub(b"", data).translate(
        None, _NOT_BRACKETS)
    if not brackets:
        return 0
    codes = np.frombuffer(brackets, dtype=np.uint8)
    steps = np.where((codes == ord("[")) | (codes == ord("{")), 1, -1)
    return max(int(np.cumsum(steps).max()), 0)


def check_nesting(text: str | bytes, what: str, path: str | Path, toml: bool = False,
                  limit: int = MAX_NESTING) -> None:
    """Refuse a document nested deeper than ``limit`` in one line naming the file.

    Parameters
    ----------
    text : str or bytes
        The document (bytes as UTF-8).
    what : str
        What the file is, for the message.
    path : str or pathlib.Path
        The file, for the message.
    toml : bool
        The document is TOML (else JSON).
    limit : int
        Deepest nesting allowed (default :data:`MAX_NESTING`).

    Raises
    ------
    ValueError
        If the document nests lists or tables more than ``limit`` deep.
    """
    depth = nesting_depth(text, toml)
    if depth > limit:
        raise ValueError(f"{what} {path} is nested {depth} levels deep, more than the "
                         f"{limit} a {what} can be")


def parse_json(data: bytes | str, what: str, path: str | Path,
               limit: int = MAX_NESTING) -> Any:
    """A JSON document parsed, its nesting checked first, or a one-line error naming the file.

    Parameters
    ----------
    data : bytes or str
        The file's content (bytes are decoded as UTF-8).
    what : str
        What the file is, for the messages.
    path : str or pathlib.Path
        The file, for the messages.
    limit : int
        Deepest nesting allowed (default :data:`MAX_NESTING`).

    Returns
    -------
    object
        The parsed document.

    Raises
    ------
    ValueError
        If the content is not UTF-8, nested too deeply or not JSON.
    """
    text = decode_text(data, what, path) if isinstance(data, bytes) else data
    check_nesting(data, what, path, limit=limit)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{what} {path} is not JSON: {exc}") from None
    except RecursionError:
        raise ValueError(f"{what} {path} is nested too deeply") from None


def read_json_file(path: str | Path, what: str, limit: int = MAX_CONFIG_BYTES, *,
                   missing: str | None = None) -> Any:
    """A JSON file read by :func:`read_file_bytes` and parsed by :func:`parse_json`.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the messages.
    limit : int
        Largest size read [bytes].
    missing : str, optional
        The message for a missing file.

    Returns
    -------
    object
        The parsed document.

    Raises
    ------
    ValueError
        One line naming the file: missing, not a regular file, too large, not
        UTF-8, nested too deeply, not JSON.
    """
    return parse_json(read_file_bytes(path, what, limit, missing=missing), what, path)


def parse_toml(text: str, what: str, path: str | Path) -> dict:
    """A TOML document parsed, its nesting checked first, or a one-line error naming the file.

    Parameters
    ----------
    text : str
        The document.
    what : str
        What the file is, for the messages.
    path : str or pathlib.Path
        The file, for the messages.

    Returns
    -------
    dict
        The parsed tables.

    Raises
    ------
    ValueError
        If the document is nested too deeply or not valid TOML.
    """
    import tomllib
    check_nesting(text, what, path, toml=True)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{what} {path} is not valid TOML: {exc}") from None
    except RecursionError:
        raise ValueError(f"{what} {path} is nested too deeply") from None


def require_field(data: Any, key: str, kinds: type | tuple[type, ...], what: str,
                  path: str | Path, allow_none: bool = False) -> Any:
    """``data[key]`` checked to be of ``kinds``, or a one-line error naming the file and field.

    Parameters
    ----------
    data : object
        A parsed JSON object (a ``dict``; anything else is refused too).
    key : str
        The field.
    kinds : type or tuple of type
        The types accepted (``bool`` is never taken for ``int`` or ``float``).
    what : str
        What the file is, for the message.
    path : str or pathlib.Path
        The file, for the message.
    allow_none : bool
        Accept ``null``.

    Returns
    -------
    object
        The field's value.

    Raises
    ------
    ValueError
        If ``data`` is not an object, lacks ``key`` or holds a value of another type.
    """
    if not isinstance(data, dict):
        raise ValueError(f"{what} {path}: expected a JSON object, got {json_kind(data)}")
    if key not in data:
        raise ValueError(f"{what} {path}: field {key!r} is missing")
    value = data[key]
    kinds = kinds if isinstance(kinds, tuple) else (kinds,)
    if value is None and allow_none:
        return value
    if isinstance(value, bool) and bool not in kinds or not isinstance(value, kinds):
        names = " or ".join(_JSON_NAMES.get(k, k.__name__) for k in kinds)
        raise ValueError(f"{what} {path}: field {key!r} must be {names}, got "
                         f"{json_kind(value)}")
    return value


_JSON_NAMES = {dict: "an object", list: "a list", str: "a string", int: "an integer",
               float: "a number", bool: "true or false"}


def json_kind(value: Any) -> str:
    """What a parsed JSON value is, for a message: ``"null"``, ``"a list"``, ``"an integer (3)"``.

    Parameters
    ----------
    value : object
        A value of a parsed JSON document.

    Returns
    -------
    str
        Its JSON kind (numbers and booleans with their value).
    """
    if value is None:
        return "null"
    for kind, name in ((bool, "true or false"), (dict, "an object"), (list, "a list"),
                       (str, "a string"), (int, "an integer"), (float, "a number")):
        if isinstance(value, kind):
            return f"{name} ({value!r})" if kind in (int, float, bool) else name
    return type(value).__name__
