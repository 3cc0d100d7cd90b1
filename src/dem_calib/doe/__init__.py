"""Experimental designs in coded units (-1 low, +1 high), coding and steepest ascent."""

from .box_behnken import box_behnken
from .central_composite import central_composite
from .coding import to_actual, to_coded
from .factorial import full_factorial, multilevel_factorial
from .latin_hypercube import latin_hypercube
from .plackett_burman import plackett_burman, screening_effects
from .steepest_ascent import ascent_path, best_step
from .table import design_table

__all__ = [
    "ascent_path", "best_step", "box_behnken", "central_composite", "design_table",
    "full_factorial", "latin_hypercube", "multilevel_factorial", "plackett_burman", "screening_effects",
    "to_actual", "to_coded",
]
