"""Response surfaces (OLS + ANOVA in coded units) and target solving."""

from .response_surface import ResponseSurface, fit_response_surface, reduce
from .target import MultiTargetSolution, TargetSolution, solve_target, solve_targets

__all__ = [
    "MultiTargetSolution", "ResponseSurface", "TargetSolution", "fit_response_surface",
    "reduce", "solve_target", "solve_targets",
]
