"""The augmented search state of PAA* (paper, Section 3):
``s = <(x, y), Grounded | Jumping | Falling, (x_g, y_g), v0>``.

``v0x`` is the profile's run speed in every air state, so only ``v0y`` is stored: ``0.0``
when grounded or after walking off a ledge, ``-jump_speed`` when the air time began with a
jump (kept through the fall, as the paper requires).

Two fields beyond the paper's, for the moves that start a new air time in the air
(``search/filters/air_jump.py``, ``search/filters/wall_jump.py``): ``air_used``, the air
jumps spent since the agent last stood on ground (the remaining ones are ``air_jumps -
air_used``), and ``kick``, 1 while the air time is a wall jump's kick (its horizontal speed
is the kick's). Both default to 0, the value of every grounded state: landing resets them,
so every constructor of a grounded state is right as it stands. A wall slide's release
starts a fall with ``v0y = +wall_slide_speed`` (downward), the one case of ``v0y > 0``.
"""

from __future__ import annotations

from typing import NamedTuple

GROUNDED = 0
JUMPING = 1
FALLING = 2

MODE_NAMES = ("grounded", "jumping", "falling")


class State(NamedTuple):
    """Immutable and hashable, so it can key A*'s dictionaries directly."""

    x: int
    y: int
    mode: int  # GROUNDED | JUMPING | FALLING
    gx: int  # last ground cell (the take-off cell while in the air)
    gy: int
    v0y: float  # initial vertical velocity of the current air time, cells/s (> 0 only for a wall slide's release)
    air_used: int = 0  # air jumps spent in this time aloft (0 on the ground: landing resets)
    kick: int = 0  # 1 while the air time is a wall jump's kick

    @property
    def cell(self) -> tuple[int, int]:
        """``(x, y)``, the search cell."""
        return (self.x, self.y)

    @property
    def origin(self) -> tuple[int, int]:
        """``(gx, gy)``, the take-off cell of the current air time (the cell itself on the ground)."""
        return (self.gx, self.gy)

    @property
    def mode_name(self) -> str:
        """The movement state's name (grounded, jumping, falling)."""
        return MODE_NAMES[self.mode]


def grounded(x: int, y: int) -> State:
    """The Grounded state at ``(x, y)``: its own origin, at rest."""
    return State(x, y, GROUNDED, x, y, 0.0)
