r"""Robustness sweeps of the paper's section 7 (Fig. 13) and parametric uncertainty.

Every point of a sweep is one run of the nonlinear vehicle; the cost is the
paper's eq. (20) summed over the samples of the run
(:func:`model.evaluation.metrics.eq20_cost`),

.. math::

    J = \frac{1}{2} \sum_{k=0}^{N-1} \sum_{i=1}^{5} z_i(t_k)^2
      = \frac{1}{2 h} \sum_{i=1}^{5} \mathrm{ISE}_i ,
    \qquad \mathrm{ISE}_i = \sum_k h\, z_i(t_k)^2 ,

with ``z_1..z_4`` the body corners ``z_s1..z_s4`` and ``z_5`` the seat
``z_us5`` (``point5="seat"``, default) or the body point under the seat
``z_s5`` (``point5="body"``); both are integrated in every run, so the choice
costs nothing. ``J`` is in m^2 (a sum of squared metres over samples) and the
step ``h`` is fixed (1 ms in Fig. 13), so that the sums of different cases
compare. ``docs/sweeps.md`` gives every definition and the measured results.

Sweeps (names for :func:`select_sweeps`):

* ``fig13a`` / ``fig13b``: sine / square road at 0.1 Hz on all four wheels in
  phase, amplitude 0.01 to 0.1 m;
* ``fig13c`` / ``fig13d``: constant roll torque ``T_x`` / pitch torque ``T_y``,
  1 000 to 10 000 N m from t = 0, on one seeded ISO 8608 road;
* ``spring``, ``damper``, ``actuator``: the uncertainty factors of
  :class:`model.parameters.Uncertainty`, 0.7 to 1.3, and ``friction``: ``mu``,
  0 to 200 N, on the training square road (:func:`model.roads.profiles.training_road`);
* ``montecarlo``: all four drawn at random together (seeded), the spread of J.

One module per job; dependencies point down this list, never up:

* :mod:`~analysis.sweeps.budget`: the memory a run needs, checked before it starts;
* :mod:`~analysis.sweeps.spec`: what a sweep is (roads, points, settings,
  the names of the sweeps);
* :mod:`~analysis.sweeps.define`: the named sweeps built from the settings
  (:func:`define_sweeps`) and the memory each needs;
* :mod:`~analysis.sweeps.contenders`: the vehicles compared, as picklable
  specifications;
* :mod:`~analysis.sweeps.stats`: Monte Carlo statistics, the spread over
  seeds and text tables;
* :mod:`~analysis.sweeps.results`: the costs of a sweep and of a run;
* :mod:`~analysis.sweeps.rest`: where every run starts (the contender's rest state);
* :mod:`~analysis.sweeps.evaluate`: one batch of points for one contender;
* :mod:`~analysis.sweeps.cache`: the cache key and files;
* :mod:`~analysis.sweeps.distributed`: batches on a Dask cluster;
* :mod:`~analysis.sweeps.run`: :func:`run_sweeps`, cache first, then here or on Dask;
* :mod:`~analysis.sweeps.plots`: the figures (pyplot-free);
* :mod:`~analysis.sweeps.files`: ``sweeps.json``, ``.csv`` and ``.pdf``;
* :mod:`~analysis.sweeps.cli`: ``python -m analysis.sweeps`` (a command line, not
  part of this namespace: ``from analysis.sweeps.cli import main``).
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.sweeps.budget": (
        "POINTS_PER_CALL", "ROADS_KEPT", "ROAD_BYTES_PER_SAMPLE", "BLOCK_BYTES_PER_SAMPLE",
        "POINT_BYTES", "batch_bytes", "check_memory"),
    "analysis.sweeps.spec": (
        "SIGNALS", "POINT5_SIGNALS", "FIG13_SWEEPS", "UNCERTAINTY_SWEEPS", "CAPACITY_SWEEPS",
        "MONTE_CARLO", "SWEEP_NAMES", "SWEEP_GROUPS", "DISTRIBUTIONS", "QUICK",
        "UNCERTAIN_PARAMETERS", "RoadSpec", "SweepPoint", "SweepSpec", "SweepSettings",
        "check_point5", "select_sweeps", "parameter_overrides"),
    "analysis.sweeps.define": ("define_sweeps", "sweep_memory"),
    "analysis.sweeps.contenders": (
        "ContenderSpec", "contender_specs", "seed_specs"),
    "analysis.sweeps.stats": (
        "PERCENTILES", "SPREAD_STATISTICS", "monte_carlo_stats", "seed_groups", "seeds_spread",
        "format_summary"),
    "analysis.sweeps.results": ("SweepCosts", "SweepsResult"),
    "analysis.sweeps.rest": ("REST_METHOD", "rest_key", "rest_states"),
    "analysis.sweeps.evaluate": ("evaluate_sweep",),
    "analysis.sweeps.start": ("START_SWEEPS", "START_FILE", "START_SCHEMA_VERSION",
                              "start_effect", "write_start_effect", "read_start_effect"),
    "analysis.sweeps.cache": (
        "CACHE_VERSION", "CacheWarning", "code_fingerprint", "cache_key", "cache_path",
        "load_cached", "store"),
    "analysis.sweeps.distributed": (
        "SCHEDULER_TIMEOUT", "DEFAULT_PORT", "require_distributed", "parse_address",
        "probe_scheduler", "worker_runner", "evaluate_points", "evaluate_on_cluster"),
    "analysis.sweeps.run": ("run_sweeps",),
    "analysis.sweeps.plots": (
        "STYLE", "REJECTED", "plot_fig13", "plot_fig13_relative", "plot_uncertainty",
        "plot_monte_carlo", "plot_capacity", "sweep_figures"),
    "analysis.sweeps.files": (
        "CSV_COLUMNS", "SPREAD_COLUMNS", "SPREAD_CSV", "PDF_METADATA", "OUTPUT_NAMES", "MANIFEST",
        "csv_bytes", "spread_csv_bytes", "write_outputs", "read_outputs"),
})
