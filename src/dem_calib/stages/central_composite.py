"""Face-centred central composite: the quadratic design for two factors or more (a
Box-Behnken needs three); run, fitted and solved as the Box-Behnken is."""

from __future__ import annotations

from ..doe.central_composite import central_composite
from .box_behnken import BoxBehnken


class CentralComposite(BoxBehnken):
    kind = "central_composite"

    def preview(self, space):
        coded = central_composite(len(space.names), self.config.centre_points)
        return coded, (f"face-centred central composite, {len(coded)} points with "
                       f"{self.config.centre_points} centre points")
