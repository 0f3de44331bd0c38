"""Several seeds of one tuning run, their summary and its report."""
