"""``falling-movement`` (paper, Figure 4c): the candidate stays Falling, with the take-off cell
and v0 of its air time."""

from __future__ import annotations

import pytest
from helpers import FALLING, GROUNDED, JUMPING, State, candidate, check, ctx_for, falling

LEVEL = """
....
#...
....
....
"""


@pytest.mark.parametrize("v0y", [0.0, -18.7], ids=["off a ledge", "end of a jump"])
def test_candidate_of_a_falling_state_is_accepted_as_is(v0y):
    ctx = ctx_for(LEVEL)
    state = falling(1, 1, origin=(0, 0), v0y=v0y)
    cand = candidate(state, 2, 2)
    assert check("falling-movement", state, cand, ctx) is cand


@pytest.mark.parametrize("mode", [GROUNDED, JUMPING])
def test_a_candidate_in_another_mode_is_made_falling_with_the_states_air_time(mode):
    ctx = ctx_for(LEVEL)
    state = falling(1, 1, origin=(0, 0), v0y=-18.7)
    out = check("falling-movement", state, State(2, 2, mode, 2, 2, 0.0), ctx)
    assert (out.mode, out.cell, out.origin, out.v0y) == (FALLING, (2, 2), (0, 0), -18.7)
