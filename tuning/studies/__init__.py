"""Studies that re-tune: the optimiser comparison."""
