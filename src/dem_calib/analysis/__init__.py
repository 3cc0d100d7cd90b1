"""Response surfaces (OLS + ANOVA in coded units), target solving and identification."""

from .identification import Family, family, likelihood_variance, pair_plot
from .response_surface import ResponseSurface, fit_response_surface, reduce
from .target import MultiTargetSolution, TargetSolution, solve_target, solve_targets

__all__ = [
    "Family", "MultiTargetSolution", "ResponseSurface", "TargetSolution", "family",
    "fit_response_surface", "likelihood_variance", "pair_plot", "reduce", "solve_target",
    "solve_targets",
]
