"""The progress bar every command line shows on standard error.

One builder, :func:`progress_bar`: a ``tqdm`` bar on ``sys.stderr`` that
follows the terminal's width, and a disabled one (it shows nothing, its
methods still work) under ``--quiet``. ``tqdm`` is imported when a bar is
made, so a command's ``--help`` does not load it.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["progress_bar"]


def progress_bar(total: int | float | None, desc: str, unit: str, quiet: bool = False) -> Any:
    """A ``tqdm`` progress bar on standard error, disabled when ``quiet``.

    Parameters
    ----------
    total : int or float or None
        Units of the whole run (None: unknown, the bar only counts).
    desc : str
        What the bar counts, shown before it (``"ABC cycles"``).
    unit : str
        The name of one unit (``"cycle"``, ``"run"``).
    quiet : bool
        Show nothing: the bar is disabled (``update``, ``set_postfix_str`` and
        ``close`` still work and do nothing).

    Returns
    -------
    tqdm.tqdm
        The bar (``dynamic_ncols``: as wide as the terminal); close it, or
        use it as a context manager.
    """
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True,
                disable=bool(quiet))
