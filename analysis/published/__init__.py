"""The published results as code: every number README.md and ``docs/`` quote, regenerated.

``python -m analysis.published`` runs (or reads from its cache) every experiment
a page quotes (:mod:`.experiments`: the workbench's own commands), writes a small
summary of each to ``docs/data/`` (:mod:`.summaries`, :mod:`.run`) and renders
the tables and findings of the pages between their markers from those summaries
(:mod:`.blocks`, :mod:`.format`, :mod:`.pages`). ``--quick`` runs the same chain at a fraction of
the cost into ``reports/published/quick/``; ``--check`` says which pages differ
from what the committed summaries render.
"""

from model.workbench import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "analysis.published.experiments": ("EXPERIMENTS", "Experiment", "experiment_key"),
    "analysis.published.run": ("regenerate",),
    "analysis.published.blocks": ("BLOCKS", "find_block"),
    "analysis.published.format": ("Block",),
    "analysis.published.pages": ("PAGES", "render_pages", "read_summaries", "stale_pages"),
})
