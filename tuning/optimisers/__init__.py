"""The optimisers: the Artificial Bee Colony and the pymoo ones (PSO, DE, CMA-ES) at equal budget."""
