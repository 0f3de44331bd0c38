"""The linearised plant as python-control state-space models, its modes and its files.

The matrices come from :func:`model.linear.linearize` (CasADi's exact
Jacobians of the simulated equations). :func:`linear_system` wraps them in a
named :class:`control.StateSpace`, :func:`modal_table` lists the modes and
:func:`write_linear_system` / :func:`read_linear_system` store a model as
``.npz``, ``.json`` or a MATLAB ``.mat``. ``python -m analysis.linearize`` is
the command line (:mod:`analysis.linearize`).

Modules, from the bottom up: :mod:`~analysis.linear.point` (operating
points), :mod:`~analysis.linear.system` (the state-space model),
:mod:`~analysis.linear.modes` (the modal table), :mod:`~analysis.linear.files`
(the files and the result set).
"""

from analysis.linear import files, modes, point, system
from analysis.linear.point import *  # noqa: F401,F403
from analysis.linear.system import *  # noqa: F401,F403
from analysis.linear.modes import *  # noqa: F401,F403
from analysis.linear.files import *  # noqa: F401,F403

__all__ = [*point.__all__, *system.__all__, *modes.__all__, *files.__all__]
"""The public API: each module's own ``__all__``, from the bottom up."""
