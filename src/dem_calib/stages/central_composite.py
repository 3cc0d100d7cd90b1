"""Face-centred central composite: the quadratic design for two factors or more (a
Box-Behnken needs three); run, fitted and solved as the Box-Behnken is."""

from __future__ import annotations

from typing import Literal

from ..doe.central_composite import central_composite
from .box_behnken import BoxBehnken, BoxBehnkenStage


class CentralCompositeStage(BoxBehnkenStage):
    """Face-centred (axial points on the faces: every run inside the ranges)."""
    kind: Literal["central_composite"]

    def check(self, earlier, n_parameters, active):
        if active < 2:
            raise ValueError(f"a central composite design needs at least 2 active factors, {active} are left")
        return active


class CentralComposite(BoxBehnken):
    Config = CentralCompositeStage

    def preview(self, space):
        coded = central_composite(len(space.names), self.config.centre_points)
        return coded, (f"face-centred central composite, {len(coded)} points with "
                       f"{self.config.centre_points} centre points")
