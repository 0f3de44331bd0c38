"""Output folders that cannot be silently wrong: checked, locked, sealed and written as a set.

* :func:`check_output_folder` refuses, before any work is done, an output
  folder that is a file, lies under a file, or cannot be written.
* :class:`FolderLock` gives one process at a time the right to write into a
  folder; a second run into the same folder is refused with the first run's
  process id. With a :class:`Claim` it also keeps, in the lock file, the
  settings of each kind of result written there, and refuses to replace a
  result of other settings unless told to (``overwrite``).
* :func:`seal` and :func:`unseal` add and check a SHA-256 digest of a JSON
  document's content (checkpoints), so a hand-edited or damaged file is
  refused instead of producing a different result.
* :func:`write_file_set` writes several files as one result set: all of
  them under temporary names, a manifest marked incomplete, the renames,
  then the manifest with the digest of every file, last.
  :func:`verify_file_set` checks the files against it, so a reader never
  takes a mixture of two runs (for example after a run was killed between
  two of its writes) for one result.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Collection, Iterable, Mapping

from model.workbench.errors import SettingError
from model.workbench.files import atomic_write_bytes, file_digest, jsonable, stage_bytes
from model.workbench.reading import parse_json, read_file_bytes

__all__ = ["check_output_folder", "FolderLock", "Claim", "seal", "unseal", "content_digest",
           "write_file_set", "verify_file_set", "check_set_member", "LOCK_NAME", "DIGEST_KEY"]

LOCK_NAME = ".lock"
"""Name of the lock file a run holds in its output folder."""
DIGEST_KEY = "sha256"

"""Key of the content digest in a sealed JSON document."""

_MAX_MANIFEST_BYTES = 2**24
"""Largest manifest of a result set read (16 MiB; one is a few KiB)."""
_MAX_LOCK_BYTES = 2**20
"""Largest lock file read (1 MiB; one holds a process id and a few command lines)."""


def check_output_folder(path: str | Path, option: str = "out") -> Path:
    """The output folder, created if needed, or a clear error.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.
    option : str
        The setting that named it, for the messages (default ``"out"``, the
        argument of the library functions that write a folder; a command words
        it as its flag, :func:`model.workbench.cli.flags_in_errors`).

    Returns
    -------
    pathlib.Path
        The folder, existing and writable.

    Raises
    ------
    ValueError
        If ``path`` is an existing file, lies under a file, or cannot be
        created or written, or is empty (the message names ``option`` and
        the reason).
    """
    if not str(path).strip():
        raise SettingError(f"{option} is empty: give a folder", option)
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise SettingError(f"{option} {path} is a file, not a folder", option)
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise SettingError(f"{option} {path} lies under {parent}, which is a file",
                                   option)
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SettingError(f"{option} {path} cannot be created: {exc.strerror or exc}",
                           option) from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise SettingError(f"{option} {path} is not writable", option)
    return path


@dataclass(frozen=True)
class Claim:
    """A run's claim on one kind of result in its output folder.

    :class:`FolderLock` keeps, in the folder's lock file, the ``settings`` of
    the last run of each ``kind`` that held the folder. A run whose ``kind``
    of result is present (a file matching one of ``present``) and was made with
    other settings, or by a run that left no record of them, is refused
    unless ``overwrite``: a result is never replaced by one of other settings
    without being told.

    Parameters
    ----------
    kind : str
        The file a result of this kind is known by (its manifest, or its one
        file), relative to the folder: the key of its record.
    settings : tuple of str
        What shapes the result: the command and the words of its options that
        change it (:func:`model.workbench.cli.output_claim`).
    overwrite : bool
        Replace a result of other settings.
    present : tuple of str
        Glob patterns, relative to the folder, of the files whose presence
        means a result of this kind is there (default: ``kind`` alone).
    flag : str
        How the caller says ``overwrite``, for the message (default
        ``"overwrite=True"``; a command gives ``"--overwrite"``).
    """

    kind: str
    settings: tuple[str, ...]
    overwrite: bool = False
    present: tuple[str, ...] = ()
    flag: str = "overwrite=True"

    def __post_init__(self) -> None:
        if not self.kind:
            raise ValueError("a claim needs the kind of result it is for")
        object.__setattr__(self, "settings", tuple(str(w) for w in self.settings))

    def held(self, folder: Path) -> bool:
        """Whether ``folder`` holds a result of this kind.

        Parameters
        ----------
        folder : pathlib.Path
            The output folder.

        Returns
        -------
        bool
            True when a file matches one of the patterns.
        """
        return any(any(folder.glob(pattern)) for pattern in (self.present or (self.kind,)))


def _lock_record(fh: Any, path: Path) -> dict[str, Any]:
    """The record kept in an open lock file: ``pid`` and ``results`` (settings by kind)."""
    fh.seek(0)
    try:
        text = fh.read(_MAX_LOCK_BYTES)
    except (UnicodeDecodeError, OSError):
        text = ""
    try:
        doc = parse_json(text, "lock file", path)
    except ValueError:
        doc = None
    if not isinstance(doc, dict):  # a bare process id, or damaged: no record of settings
        return {"pid": text.strip()[:40] or "unknown", "results": {}}
    results = doc.get("results")
    doc["results"] = ({k: v for k, v in results.items() if isinstance(v, list)}
                      if isinstance(results, dict) else {})
    return doc


def _shown_settings(words: Any) -> str:
    text = " ".join(str(w) for w in words)
    return text if len(text) <= 160 else text[:157] + "..."


class FolderLock:
    """Exclusive right to write into an output folder (``fcntl.flock`` on ``.lock``).

    The lock is advisory and held by an open file, so the system releases it
    when the process ends, even on ``kill -9``: a stale lock never blocks a
    later run. The lock file holds the holder's process id and the settings
    of each kind of result written into the folder (:class:`Claim`).

    Parameters
    ----------
    folder : str or Path
        The output folder (created if needed).
    option : str
        The setting that named the folder, for messages (as in
        :func:`check_output_folder`).
    claim : Claim, optional
        The kind of result this run writes and its settings: a result of that
        kind and of other settings already in the folder is refused unless
        ``claim.overwrite``; the claim is recorded once the lock is taken (a run
        stopped part-way, whose finished parts are of its settings, keeps it and
        resumes), and the earlier record is put back by :meth:`keep_previous` (a
        run that wrote nothing of its result).

    Examples
    --------
    >>> with FolderLock("reports/abc"):          # doctest: +SKIP
    ...     write_results()
    """

    def __init__(self, folder: str | Path, option: str = "out",
                 claim: Claim | None = None) -> None:
        self.folder = check_output_folder(folder, option)
        self.option = option
        self.claim = claim
        self._fh = None
        self._record: dict[str, Any] = {}
        self._before: Any = None

    def __enter__(self) -> "FolderLock":
        import fcntl

        path = self.folder / LOCK_NAME
        try:
            fh = open(path, "a+")
        except OSError as exc:
            raise SettingError(f"{self.option} {self.folder} cannot be locked: "
                               f"{exc.strerror or exc}", self.option) from None
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            holder = _lock_record(fh, path)["pid"]
            fh.close()
            if exc.errno in (errno.EAGAIN, errno.EACCES):
                raise SettingError(f"{self.option} {self.folder} is in use by another run "
                                   f"(pid {holder}); wait for it to finish or choose another "
                                   f"{self.option}", self.option) from None
            raise SettingError(f"{self.option} {self.folder} cannot be locked: "
                               f"{exc.strerror or exc}", self.option) from None
        record = _lock_record(fh, path)
        claim = self.claim
        if claim is not None:
            before = record["results"].get(claim.kind)
            if (not claim.overwrite and before != list(claim.settings)
                    and claim.held(self.folder)):
                fh.close()
                made = (f"made by: {_shown_settings(before)}" if before is not None
                        else "made without a record of its settings")
                raise SettingError(f"{self.option} {self.folder} holds a result of other "
                                   f"settings ({claim.kind}, {made}); give {claim.flag} to "
                                   f"replace it, or choose another {self.option}",
                                   self.option) from None
            self._before = before
            record["results"][claim.kind] = list(claim.settings)
        record["pid"] = os.getpid()
        self._fh, self._record = fh, record
        self._write_record()
        return self

    def _write_record(self) -> None:
        fh = self._fh
        fh.seek(0)
        fh.truncate()
        fh.write(json.dumps(self._record, sort_keys=True) + "\n")
        fh.flush()

    def keep_previous(self) -> None:
        """Give the claimed kind of result its earlier record back: the run wrote nothing of
        that kind (a failed run that kept the folder's good result), so the folder still holds
        the earlier run's."""
        if self._fh is None or self.claim is None:
            return
        results = self._record["results"]
        if self._before is None:
            results.pop(self.claim.kind, None)
        else:
            results[self.claim.kind] = self._before
        self._write_record()

    def __exit__(self, *exc: Any) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None


def content_digest(data: Any) -> str:
    """SHA-256 of a JSON value in canonical form (sorted keys, no spaces).

    Parameters
    ----------
    data : object
        A value :func:`model.workbench.files.jsonable` converts.

    Returns
    -------
    str
        The digest in hexadecimal.
    """
    text = json.dumps(jsonable(data), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def seal(data: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of ``data`` with the digest of its content under :data:`DIGEST_KEY`.

    Parameters
    ----------
    data : mapping of str to object
        A JSON document (an earlier digest in it is replaced).

    Returns
    -------
    dict
        The document and its :func:`content_digest`.
    """
    body = {k: v for k, v in data.items() if k != DIGEST_KEY}
    return {**body, DIGEST_KEY: content_digest(body)}


def unseal(data: Any, source: str | Path) -> dict[str, Any]:
    """Check the digest of a sealed document and return it without the digest.

    Parameters
    ----------
    data : object
        The document as read (:func:`json.loads`).
    source : str or pathlib.Path
        Where it was read from, for the messages.

    Returns
    -------
    dict
        The document without :data:`DIGEST_KEY`.

    Raises
    ------
    ValueError
        If ``data`` is not an object, has no digest, or its content does not
        match the digest (the file was edited or damaged).
    """
    if not isinstance(data, dict):
        raise ValueError(f"{source}: expected a JSON object, got {type(data).__name__}")
    if DIGEST_KEY not in data:
        raise ValueError(f"{source}: no content digest ({DIGEST_KEY!r}); the file was not "
                         f"written by this version or was edited")
    body = {k: v for k, v in data.items() if k != DIGEST_KEY}
    if content_digest(body) != data[DIGEST_KEY]:
        raise ValueError(f"{source}: content does not match its digest: the file was edited "
                         f"or damaged")
    return body


def _manifest_bytes(doc: Mapping[str, Any]) -> bytes:
    return (json.dumps(jsonable(seal(jsonable(dict(doc)))), indent=2, allow_nan=False)
            + "\n").encode()


def _write_manifest(path: Path, doc: Mapping[str, Any]) -> Path:
    return atomic_write_bytes(path, _manifest_bytes(doc))


def write_file_set(folder: str | Path, files: Mapping[str, bytes], manifest: str,
                   info: Mapping[str, Any] | None = None, members: Iterable[str] = ()) -> Path:
    """Write files as one result set that a reader sees whole, old or new, or refuses.

    1. Every file is written under a temporary name in ``folder`` (a full
       disk or any error stops here: the earlier set is intact).
    2. The manifest is replaced by one marked incomplete.
    3. The files are renamed into place; ``members`` of the set not written
       this time are removed (no stale file of another run stays beside the
       new ones).
    4. The complete manifest is renamed into place last: the size and
       SHA-256 of every file, sealed (:func:`seal`); it is staged in step 1
       with the files, so a disk too full for it stops the write there.

    :func:`verify_file_set` accepts the set only after step 4.

    Parameters
    ----------
    folder : str or Path
        The folder of the set (created if missing).
    files : mapping of file name to content
        The files of the set, as bytes.
    manifest : str
        Name of the manifest file.
    info : mapping, optional
        Extra entries of the manifest (the command, the seed ...).
    members : iterable of str
        Every file name that can belong to this kind of set.

    Returns
    -------
    Path
        The manifest.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    info = dict(info or {})
    staged: dict[str, Path] = {}
    entries = {name: {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
               for name, data in files.items()}
    final = None
    try:
        for name, data in files.items():
            staged[name] = stage_bytes(folder / name, data)
        final = stage_bytes(folder / manifest,
                            _manifest_bytes({**info, "complete": True, "files": entries}))
        _write_manifest(folder / manifest, {**info, "complete": False, "files": {}})
        for name, tmp in staged.items():
            os.replace(tmp, folder / name)
        staged.clear()
        for name in members:
            if name not in files and (folder / name).is_file():
                (folder / name).unlink()
        os.replace(final, folder / manifest)
    finally:
        for tmp in [*staged.values(), final]:
            if tmp is not None and tmp.exists():
                tmp.unlink()
    return folder / manifest


def verify_file_set(folder: str | Path, manifest: str) -> dict[str, Any]:
    """Check a result set against its manifest; return the manifest's content.

    Parameters
    ----------
    folder : str or pathlib.Path
        The folder of the set.
    manifest : str
        Name of the manifest file.

    Returns
    -------
    dict
        The manifest, unsealed: ``complete``, ``files`` (size and SHA-256 of each) and the
        extra entries given to :func:`write_file_set`.

    Raises
    ------
    ValueError
        If the manifest is missing, damaged, or a file is missing or differs
        from what the manifest records (a run was interrupted between its
        writes, or a file was changed afterwards).
    """
    folder = Path(folder)
    path = folder / manifest
    raw = read_file_bytes(path, "manifest", _MAX_MANIFEST_BYTES,
                          missing=f"{path} is missing: {folder} holds no complete result set")
    doc = unseal(parse_json(raw, "manifest", path), path)
    if doc.get("complete") is False:
        raise ValueError(f"{folder}: the result set is incomplete: a run is writing it now, "
                         f"or was interrupted while writing it (then rerun it)")
    files = doc.get("files")
    if not isinstance(files, dict):
        raise ValueError(f"{path}: no 'files' entry")
    for name, entry in files.items():
        f = folder / name
        if not f.is_file():
            raise ValueError(f"{folder}: {name} of the result set is missing")
        if f.stat().st_size != entry.get("bytes") or file_digest(f) != entry.get("sha256"):
            raise ValueError(f"{folder}: {name} does not belong to the result set recorded in "
                             f"{manifest} (a run was interrupted while writing, or the file "
                             f"was changed); rerun or restore the folder")
    return doc


def check_set_member(path: str | Path, manifest: str, members: Collection[str],
                     what: str | None = None) -> None:
    """Refuse a file whose folder's result set is incomplete, mixed or edited.

    A file without a manifest beside it (written before manifests existed, or a
    copy) is accepted as it is; beside one, the set must verify
    (:func:`verify_file_set`) and, if the file is one of ``members``, hold it.

    Parameters
    ----------
    path : str or pathlib.Path
        The file read.
    manifest : str
        Name of the set's manifest in the file's folder.
    members : collection of str
        Every file name that can belong to this kind of set.
    what : str, optional
        How the messages name the file (default its path).

    Raises
    ------
    ValueError
        One line ``{what} is refused: ...``.
    """
    path = Path(path)
    folder, what = path.parent, what or str(path)
    if not (folder / manifest).exists():
        return
    try:
        doc = verify_file_set(folder, manifest)
    except ValueError as exc:
        raise ValueError(f"{what} is refused: {exc}") from None
    if path.name in members and path.name not in (doc.get("files") or {}):
        raise ValueError(f"{what} is refused: it is not part of the result set recorded in "
                         f"{folder / manifest} (left over from another run)")
