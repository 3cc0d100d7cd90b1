"""Central composite designs: two-level factorial + axial (star) points + centre points."""

from __future__ import annotations

import numpy as np
import pyDOE3

_FACES = {"face_centred": ("ccf", "orthogonal"), "rotatable": ("ccc", "rotatable")}


def central_composite(k: int, centre_points: int, kind: str = "face_centred") -> np.ndarray:
    """Coded central composite design for ``k >= 2`` factors.

    ``kind="face_centred"``: axial points at +-1, three levels, stays inside the ranges.
    ``kind="rotatable"``: axial points at +-alpha with alpha = (2**k)**0.25, so the
    prediction variance depends only on the distance from the centre; the axial points
    lie outside the [-1, 1] ranges (the factorial corners map to the stated low/high).
    """
    if kind not in _FACES:
        raise ValueError(f"kind must be one of {sorted(_FACES)}, not {kind!r}")
    if k < 2:
        raise ValueError("a central composite design needs at least 2 factors")
    if centre_points < 0:
        raise ValueError("centre_points must be >= 0")
    face, alpha = _FACES[kind]
    design = pyDOE3.ccdesign(k, center=(centre_points, 0), alpha=alpha, face=face)
    return np.asarray(design, dtype=float)
