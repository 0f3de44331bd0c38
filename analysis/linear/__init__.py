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
(the files and the result set), :mod:`~analysis.linear.checks` (the linear model
against the nonlinear simulator) and :mod:`~analysis.linear.facts` (the LQR
design's facts, ``lqr_facts.json``; ``python -m analysis.lqr_facts``).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.linear.point": ("OperatingPoint", "operating_point", "load_operating_point"),
    "analysis.linear.system": ("INPUT_SETS", "linear_model_matrices", "linear_system"),
    "analysis.linear.modes": ("modal_table", "format_modal_table"),
    "analysis.linear.files": (
        "FORMATS", "FILE_STEM", "MANIFEST", "write_linear_system", "linear_system_bytes",
        "read_linear_system", "export_linear_system"),
    "analysis.linear.checks": ("BUMP_COORDINATES", "bump_difference", "bump_agreement"),
    "analysis.linear.facts": (
        "FACTS_FILE", "FACTS_SCHEMA_VERSION", "SAMPLE_TIME", "DESIGN_VARIANTS",
        "wheel_heave_names", "stability", "gain_structure", "closed_loop_modes",
        "design_variants", "design_facts", "write_design_facts", "read_design_facts"),
})
