"""The benchmarks: wall times of the workbench's parts, side by side in one process.

Each module is a command, run from the repository root as ``python -m
bench.<module>`` (``bench_model``, ``bench_fuzzy``, ``bench_kernel``,
``bench_tuning``, ``bench_main_job``, ``stiffness_study``). The timed ones print
their tables and, with ``--json FILE``, write the same numbers atomically as
``{"results": ..., "machine": ...}``: what does not depend on the machine
(operation counts, steps, bit-identity checks) in ``results``, every wall time
with the machine's description, load average, repeats and date in ``machine``
(:mod:`bench._timing`). ``python -m analysis.published`` runs them as published
experiments and renders docs/performance.md and docs/fuzzy.md from their summaries.
"""
