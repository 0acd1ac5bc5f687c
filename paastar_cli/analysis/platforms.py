"""Platforms and ledges, vectorised over the agent-body grids (file cells).

* A platform is a maximal horizontal run of ground positions (the agent fits and stands).
* A ledge is a platform end from which the agent can step into the air: the cell beyond
  that end is a position where the agent fits but does not stand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..body import BodyGrid
from ..levels.model import Cell


@dataclass(frozen=True)
class Platform:
    """A maximal horizontal run of ground positions in row ``y``, and its ledges."""

    y: int
    x0: int
    x1: int  # inclusive
    ledges: tuple[Cell, ...]

    @property
    def cells(self) -> list[Cell]:
        """The standing cells, left to right."""
        return [(x, self.y) for x in range(self.x0, self.x1 + 1)]

    @property
    def label(self) -> str:
        """``x,y`` or ``x0..x1,y`` for messages."""
        return f"{self.x0},{self.y}" if self.x0 == self.x1 else f"{self.x0}..{self.x1},{self.y}"

    def nearest(self, cell: Cell) -> Cell:
        """The platform cell nearest ``cell`` horizontally."""
        return (min(max(cell[0], self.x0), self.x1), self.y)


def find_platforms(body: BodyGrid) -> list[Platform]:
    """Platforms top to bottom, left to right.

    >>> from paastar_cli.levels import parse_text
    >>> b = BodyGrid.build(parse_text("......\\n.##...\\n......\\n######\\n"))
    >>> [(p.label, p.ledges) for p in find_platforms(b)]
    [('1..2,0', ((1, 0), (2, 0))), ('0..5,2', ())]
    """
    ground, valid = body.ground, body.valid
    h, w = ground.shape
    padded = np.zeros((h, w + 2), dtype=np.int8)
    padded[:, 1:-1] = ground
    diff = np.diff(padded, axis=1)
    starts_y, starts_x = np.nonzero(diff == 1)
    ends_y, ends_x = np.nonzero(diff == -1)
    air = valid & ~ground
    out = []
    for y, x0, x1 in zip(starts_y.tolist(), starts_x.tolist(), (ends_x - 1).tolist()):
        ledges = []
        if x0 - 1 >= 0 and air[y, x0 - 1]:
            ledges.append((x0, y))
        if x1 + 1 < w and air[y, x1 + 1] and (x1, y) not in ledges:
            ledges.append((x1, y))
        out.append(Platform(y=y, x0=x0, x1=x1, ledges=tuple(ledges)))
    assert len(starts_y) == len(ends_y)
    return out
