"""Pareto fronts: NSGA-II over the composite-cost terms (``python -m tuning.pareto``)."""
