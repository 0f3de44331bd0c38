"""The base class of the errors a run reports to its user in one line."""

from __future__ import annotations

__all__ = ["RunError"]


class RunError(RuntimeError):
    """A run that cannot go on for a reason its user can act on (a simulation that
    diverged, ...): command lines print it as one line ``error: ...`` and exit 2
    (:func:`model.workbench.cli.run_main`)."""
