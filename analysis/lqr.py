"""LQR state feedback on the linearised active plant (re-exported from :mod:`model.lqr`).

The design (weights, Riccati solution, the CasADi law, the closed-loop
poles) lives in :mod:`model.lqr`, so that the tuning of the weights
(``python -m tuning.abc --controller lqr``) and the analysis share it
without the tuning importing the analysis (docs/architecture.md). Every
public name of this module is still importable from here.
"""

from __future__ import annotations

from model.lqr import (DEFAULT_FORCE_BOUND, DESIGN_MODELS, INF, N_CORNERS, LQRDesign, LQRDesigner, LQRWeights,
                       closed_loop_poles, design_lqr, design_model, design_summary, is_stable,
                       lqr_controller, weight_matrices)
from model.lqr import __all__ as _MODEL_ALL

__all__ = list(_MODEL_ALL)

_ = (DEFAULT_FORCE_BOUND, DESIGN_MODELS, INF, N_CORNERS, LQRDesign, LQRDesigner, LQRWeights, closed_loop_poles,
     design_lqr, design_model, design_summary, is_stable, lqr_controller, weight_matrices)
