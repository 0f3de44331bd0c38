"""One hash of the source files that shape a cached result."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Iterable

__all__ = ["source_fingerprint"]


def source_fingerprint(root: Path, folders: Iterable[str] = (), files: Iterable[str] = ()) -> str:
    """Hash of the Python sources under ``folders`` (recursively) and of ``files``.

    Parameters
    ----------
    root : pathlib.Path
        The repository root; paths are hashed relative to it, so the hash does
        not depend on where the repository lies.
    folders : iterable of str
        Folders below ``root`` whose ``*.py`` files, subpackages included, count.
    files : iterable of str
        Single files below ``root`` that count; a missing one is skipped.

    Returns
    -------
    str
        The first 16 hexadecimal digits of the SHA-256 of every file's relative
        path and bytes, in sorted order.
    """
    paths = {p for folder in folders for p in (root / folder).rglob("*.py")}
    paths.update(root / f for f in files)
    h = hashlib.sha256()
    for path in sorted(paths):
        if path.exists():
            h.update(path.relative_to(root).as_posix().encode())
            h.update(path.read_bytes())
    return h.hexdigest()[:16]
