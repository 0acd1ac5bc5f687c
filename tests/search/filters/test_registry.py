"""The filter registry and chains are data (paper, Figures 3 and 4): ids resolve to filters,
unknown ids are errors, and a different chain changes verdicts without touching the A* core."""

from __future__ import annotations

import pytest
from helpers import GROUNDED, Reject, assert_reaches, candidate, ctx_for, jumping

from paastar_cli.search import filters
from paastar_cli.search.filters import PAPER, PAPER_CHAINS, PAPER_POST, ChainSet
from paastar_cli.search.state import FALLING, JUMPING

IDS = {
    "valid-cell",
    "hazard",
    "blocked-diagonal",
    "one-way-platform",
    "grounded-movement",
    "jumping-movement",
    "falling-movement",
    "downward-only",
    "momentum-preservation",
    "jump-reachability",
    "jump-trajectory",
    "jump-trajectory-exact",
    "transition-to-ground",
    # The moves (search/moves.py).
    "ladder",
    "one-way-drop-through",
    "drop-through",
    "wrap",
    "spring",
    "air-jump",
    "wall-jump",
}


def test_every_filter_is_registered_under_its_own_id():
    assert set(filters.all_ids()) == IDS
    for fid in IDS:
        assert filters.get(fid).id == fid


def test_unknown_id_is_a_key_error_naming_the_known_ids():
    with pytest.raises(KeyError) as excinfo:
        filters.get("nope")
    text = str(excinfo.value)
    assert "'nope'" in text
    for fid in IDS:
        assert fid in text


def test_a_chain_naming_an_unknown_filter_fails_to_build():
    with pytest.raises(KeyError, match="momentum-preservaton"):
        ChainSet.from_ids({**PAPER_CHAINS, JUMPING: ("valid-cell", "momentum-preservaton")})


def test_the_paper_chains():
    # The paper's, plus the tile-class filters (hazard, one-way-platform), which accept every
    # move on a level of solid and empty cells only.
    universal = ("valid-cell", "hazard", "blocked-diagonal")
    # The paper's grounded chain plus jump-reachability (see filters/__init__.py).
    assert tuple(PAPER_CHAINS[GROUNDED]) == (
        *universal,
        "one-way-platform",
        "grounded-movement",
        "jump-reachability",
    )
    assert tuple(PAPER_CHAINS[JUMPING]) == (
        *universal,
        "one-way-platform",
        "jumping-movement",
        "momentum-preservation",
        "jump-reachability",
        "jump-trajectory",
    )
    assert tuple(PAPER_CHAINS[FALLING]) == (
        *universal,
        "one-way-platform",
        "falling-movement",
        "downward-only",
        "momentum-preservation",
        "jump-reachability",
        "jump-trajectory",
    )
    assert tuple(PAPER_POST) == ("transition-to-ground",)
    assert [[f.id for f in chain] for chain in PAPER.chains] == [
        list(PAPER_CHAINS[m]) for m in (GROUNDED, JUMPING, FALLING)
    ]


def test_step_stamps_the_rejecting_filters_id_and_stops():
    ctx = ctx_for("......\n......\n......\n######\n")
    state = jumping(3, 1, origin=(2, 2), ctx=ctx)
    out = PAPER.step(state, candidate(state, 2, 0), ctx)  # turning back left
    assert isinstance(out, Reject)
    assert out.filter == "momentum-preservation"
    assert repr(out).startswith("Reject(momentum-preservation: cannot turn left")
    out = PAPER.step(state, candidate(state, 3, 4), ctx)  # out of the grid: first filter
    assert isinstance(out, Reject) and out.filter == "valid-cell"


# Reaching G needs a turn in the air: the jump from (2, 2) goes left round the block at
# (2, 0), bonks, falls down column 0 and must drift back right onto (1, 4) under (1, 2).
# (Found by a random search over small levels; bottom="pit".)
HOOK = """
..#..
.....
.#S..
..##.
.G..#
.#...
"""


def test_dropping_momentum_preservation_changes_the_verdict():
    assert_reaches(HOOK, None, None, False, bottom="pit")
    no_momentum = ChainSet.from_ids(
        {m: tuple(i for i in c if i != "momentum-preservation") for m, c in PAPER_CHAINS.items()}
    )
    result = assert_reaches(HOOK, None, None, True, bottom="pit", chains=no_momentum)
    xs = [s.x for s in result.steps]
    # The path really turns: from x = 2 it goes out to the left and comes back right.
    assert min(xs) < xs[-1] < 2


def test_an_empty_air_chain_is_geometry_only():
    # With no physics filters at all PAA* degenerates to plain A* on this level.
    geometric = ChainSet.from_ids(
        {m: ("valid-cell", "blocked-diagonal") for m in (GROUNDED, JUMPING, FALLING)}, post=()
    )
    text = "........\n.....G..\n.....#..\n.....#..\n.....#..\n.S...#..\n########\n"
    assert_reaches(text, None, None, False)
    assert_reaches(text, None, None, True, chains=geometric)


def test_exact_mode_swaps_the_trajectory_filter_only():
    from paastar_cli.search.filters import EXACT_CHAINS, chains_for

    for mode, ids in PAPER_CHAINS.items():
        exact = list(EXACT_CHAINS[mode])
        assert "jump-trajectory" not in exact and "jump-trajectory-exact" in exact
        # Everything else is the paper's chain, in the paper's order.
        assert [i for i in exact if i != "jump-trajectory-exact"] == [i for i in ids if i != "jump-trajectory"]
    assert chains_for("paper") is PAPER
    with pytest.raises(KeyError, match="known: paper, exact"):
        chains_for("wobbly")


def test_every_filter_declares_its_hooks_on_the_base_class():
    """The optional hooks are declared on ``Filter`` with their defaults; a filter that
    overrides one changes what the engines skip, never an answer."""
    from paastar_cli.search.filters.base import Filter

    for fid in IDS:
        f = filters.get(fid)
        assert isinstance(f, Filter), fid
        assert isinstance(f.grid_free, bool)
        assert f.allows_move(1, 0, 0) in (True, False)
    # grid-free filters run once per relative state; the others need a batch form there
    assert {fid for fid in IDS if filters.get(fid).grid_free} == {
        "jumping-movement", "falling-movement", "downward-only", "momentum-preservation",
        "jump-reachability",
    }
    # drop-through starts an air time below its take-off cell, which the arc filters' batch
    # forms (take-off = the origin) cannot express: with it the graph is built scalar.
    # spring starts a new air time where it bounces: the same, on levels with springs.
    # air-jump and wall-jump start new air times in mid-air (their candidates come from the
    # launches hook, which the batch walk does not run): the graph is built scalar with them.
    launchers = {"air-jump", "wall-jump"}
    assert all(
        filters.get(fid).has_batch or filters.get(fid).grid_free for fid in IDS - {"drop-through", "spring"} - launchers
    )
    assert all(filters.get(fid).launches.__func__ is not Filter.launches for fid in launchers)
    assert not filters.get("drop-through").has_batch


def test_a_filter_without_batch_form_sends_the_graph_to_the_scalar_builder():
    from helpers import problem_for

    from paastar_cli.search import jumpgraph
    from paastar_cli.search.filters.base import Filter, NoBatch

    class Plain(Filter):
        id = "plain"

        def check(self, state, cand, ctx):
            return cand

    with pytest.raises(NoBatch):
        Plain().batch(None, None, None, None)
    chains = ChainSet(
        chains=tuple((*c, Plain()) for c in PAPER.chains), post=PAPER.post
    )
    p = problem_for(". . G\nS . .\n# # #", chains=chains)
    assert not jumpgraph.batchable(p)
    assert jumpgraph.build(p).builder == "scalar"
    assert jumpgraph.build(problem_for(". . G\nS . .\n# # #")).builder == "batch"


def test_the_problem_owns_the_caches_and_clears_them_in_one_place():
    from helpers import problem_for

    p = problem_for(". . . . G\nS . . . .\n# # # # #")
    assert p.paastar(p.level.spawn, p.level.goal).found
    assert p.ctx.caches is p.caches and p.caches.reach
    p.clear_caches()
    assert not p.caches.reach and not p.caches.trajectory and p.caches.exact is None
