"""The errors a run reports to its user in one line.

:class:`RunError` is a run that cannot go on; :class:`SettingError` a value a
caller passed that is refused. A library message speaks of the settings a
Python caller passes (``index must be an integer in 0..4``, ``resume=True
continues it``); a command line says the same in its flags
(:func:`model.workbench.cli.flags_in_errors`: ``--index must be an integer in
0..4``, ``--resume continues it``). :class:`DiskFullError` is a file that
could not be written for want of space (the file it would have replaced is
intact).
"""

from __future__ import annotations

import errno
import re
from typing import Mapping

__all__ = ["RunError", "SettingError", "DiskFullError", "prefixed"]


class RunError(RuntimeError):
    """A run that cannot go on for a reason its user can act on (a simulation that
    diverged, ...): command lines print it as one line ``error: ...`` and exit 2
    (:func:`model.workbench.cli.run_main`)."""


class DiskFullError(OSError):
    """A file not written for want of space on its file system (``ENOSPC``, ``EDQUOT``).

    Raised by :func:`model.workbench.files.stage_bytes` (every writer of the
    workbench) before writing when the file system reports less free space
    than the file needs, or when the write itself fails for want of space;
    the temporary file is removed and the file it would have replaced is
    untouched. ``strerror`` is the whole one-line message and names the file
    (:func:`model.workbench.cli.run_main` prints it as it is); ``filename`` is
    the file. Seeds and studies in worker processes stop at the first one
    (:func:`model.workbench.processes.run_in_processes`).

    Parameters
    ----------
    code : int
        ``errno.ENOSPC`` or ``errno.EDQUOT``.
    message : str
        The one-line message, naming the file.
    filename : str
        The file that was not written.
    """

    def __init__(self, code: int = errno.ENOSPC, message: str = "no space left on device",
                 filename: str | None = None) -> None:
        super().__init__(code, message, filename)

    def __reduce__(self) -> tuple:  # picklable from a worker process
        return (type(self), (self.errno, self.strerror, self.filename))

    def __str__(self) -> str:
        return str(self.strerror)

    def prefixed(self, prefix: str, suffix: str = "") -> "DiskFullError":
        """The same error with ``prefix`` before its message (``"seed 3: "``) and
        ``suffix`` after it.

        Parameters
        ----------
        prefix : str
            The words put first.
        suffix : str
            The words put last (what to do).

        Returns
        -------
        DiskFullError
            A new error of the same code and file.
        """
        return DiskFullError(self.errno, f"{prefix}{self.strerror}{suffix}", self.filename)


class SettingError(ValueError):
    """A refused value, in a message that names the settings a Python caller passes.

    The message writes each setting as a caller does, by its name
    (``index``) or as ``name=VALUE`` (``resume=True``, ``actuator='force'``);
    :meth:`reworded` puts other words in their place, such as the flags of a
    command line (:func:`model.workbench.cli.flags_in_errors`).

    Parameters
    ----------
    message : str
        The one-line message (``str(error)``).
    *settings : str
        The names of the settings the message speaks of (``"index"``,
        ``"resume"``).

    Examples
    --------
    >>> e = SettingError("finished seeds are kept: resume=True continues", "resume")
    >>> e.reworded({"resume=True": "--resume"})
    'finished seeds are kept: --resume continues'
    """

    def __init__(self, message: str, *settings: str) -> None:
        super().__init__(message)
        self.message, self.settings = message, tuple(settings)

    def __reduce__(self) -> tuple:  # picklable from a worker process
        return (type(self), (self.message, *self.settings))

    def reworded(self, words: Mapping[str, str]) -> str:
        """The message with each setting written in other words.

        Parameters
        ----------
        words : mapping of str to str
            For a setting ``name``: the words of ``name`` (``{"index":
            "--index"}``) and, where they differ from those words followed by
            the value, of ``name=VALUE`` (``{"resume=True": "--resume"}``).
            ``name=VALUE`` without an entry of its own becomes the words of
            ``name``, a space and the value (unquoted). A setting without
            words is left as it is written.

        Returns
        -------
        str
            The reworded message.
        """
        text = self.message
        for name in self.settings:
            if name not in words and not any(w.startswith(name + "=") for w in words):
                continue
            pattern = (rf"(?<![\w./-]){re.escape(name)}"
                       r"(?:=('[^']*'|\"[^\"]*\"|[\w+-]+(?:\.[\w+-]+)*))?(?![\w/-])")

            def reword(m: re.Match, name: str = name) -> str:
                value = m.group(1)
                if value is not None and f"{name}={value}" in words:
                    return words[f"{name}={value}"]
                if name not in words:
                    return m.group(0)
                if value is None:
                    return words[name]
                return f"{words[name]} {value.strip(chr(39) + chr(34))}"

            text = re.sub(pattern, reword, text)
        return text


def prefixed(exc: ValueError, prefix: str, *settings: str) -> ValueError:
    """``exc`` with ``prefix`` before its message, of the same kind.

    Parameters
    ----------
    exc : ValueError
        The error; a :class:`SettingError` keeps its settings.
    prefix : str
        What goes before the message (``"seed 3: "``).
    *settings : str
        The settings ``prefix`` names: the new error is then a :class:`SettingError`.

    Returns
    -------
    ValueError
        A new error, to raise ``from None``.
    """
    named = (*settings, *getattr(exc, "settings", ()))
    if named or isinstance(exc, SettingError):
        return SettingError(prefix + str(exc), *dict.fromkeys(named))
    return ValueError(prefix + str(exc))
