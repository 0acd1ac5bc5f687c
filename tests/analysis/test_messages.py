"""Every message template, walked: one coordinate style (``x,y``), no unfilled field, a
sentence a designer can act on (issue 12, item 4)."""

from __future__ import annotations

import ast
import re
import string
from pathlib import Path

import pytest

from paastar_cli.analysis.messages import TEMPLATES, message, xy_text
from paastar_cli.search.filters.base import Reject

FILTERS = Path(__file__).resolve().parents[2] / "paastar_cli" / "search" / "filters"
TUPLE = re.compile(r"\(-?\d+, -?\d+\)")
WORDS = {"kind", "way", "where", "heading", "what", "how", "side", "status", "origin_text", "was", "when",
         "target", "route", "because", "reason", "why", "filter", "platform", "spawn_text"}


def _sample(template: str) -> dict[str, object]:
    """A value of the right type for each field: floats where a format spec asks for
    one, words for the named words, cells (tuples) for everything else."""
    values: dict[str, object] = {}
    for _, name, spec, _ in string.Formatter().parse(template):
        if not name:
            continue
        if spec:
            values[name] = 4.25
        elif name in WORDS:
            values[name] = {"reason": "the move to (3, 4) is blocked", "why": "bonked on (3, 4)",
                            "because": "; the move to (3, 4) is blocked", "platform": "12..14,7"}.get(name, "left")
        else:
            values[name] = (12, 7)
    return values


@pytest.mark.parametrize("name", sorted(TEMPLATES))
def test_every_finding_template_renders_in_one_style(name: str) -> None:
    text = message(name, **_sample(TEMPLATES[name]))
    assert not TUPLE.search(text), text  # cells are x,y, even inside a quoted reason
    assert "{" not in text and "}" not in text and "  " not in text, text
    assert text == text.strip() and not text.endswith("."), text
    assert text[:1] in ("", ";") or text[0].islower(), text  # the rule id comes first in every format
    if name not in ("because-enclosed", "replay-missing"):  # clauses of a message that does
        assert re.search(r"\d+,\d+|\d\.\d", text), f"{name}: a message names the cells or numbers it is about"


def test_unknowns_and_replays_say_what_to_do() -> None:
    for name in ("goal-unknown", "softlock-unknown", "platform-unknown"):
        assert "raise --max-states" in TEMPLATES[name]
    assert "--margin" in TEMPLATES["replay-failed"]
    assert "give the player a way back" in TEMPLATES["softlock"]


def _reject_templates() -> list[tuple[str, str]]:
    """Every string literal a filter passes to ``Reject`` (parts of a concatenation too)."""
    out = []
    for path in sorted(FILTERS.glob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "Reject" and node.args:
                for sub in ast.walk(node.args[0]):
                    if isinstance(sub, ast.Constant) and isinstance(sub.value, str):
                        out.append((f"{path.name}:{sub.lineno}", sub.value))
    return out


REJECTS = _reject_templates()


def test_the_walk_finds_the_filters_templates() -> None:
    assert len(REJECTS) >= 20
    assert any("exactly the" in t for _, t in REJECTS)


@pytest.mark.parametrize(("where", "template"), REJECTS, ids=[w for w, _ in REJECTS])
def test_every_filter_rejection_reaches_the_user_as_x_y(where: str, template: str) -> None:
    values = _sample(template)
    rendered = Reject(template, **values).message  # the search's own rendering, tuples
    shown = xy_text(rendered)
    assert not TUPLE.search(shown), (where, shown)
    assert "{" not in shown, (where, shown)
    for v in values.values():
        if isinstance(v, tuple):
            assert "12,7" in shown  # the cell survived the rewrite
            break


def test_a_drop_caught_by_a_one_way_tile_does_not_blame_a_ceiling() -> None:
    from paastar_cli.levels import parse_text
    from paastar_cli.physics import resolve_profile
    from paastar_cli.search.filters import chains_for
    from paastar_cli.search.filters.jump_trajectory_exact import exact_verdict
    from paastar_cli.search.problem import Problem

    # From the ledge at 1,0 every fall lands on the one-way run of row 2 first.
    problem = Problem(parse_text("S.......\n##......\n..====..\n........\n########\n"), resolve_profile(),
                      chains=chains_for("exact"))
    text = xy_text(exact_verdict(problem.ctx, 1, 0, 3, 3, 0.0).message)
    assert text.startswith("the swept box of the fall from 1,0 never gets to the height of 3,3")
    assert "ceiling" not in text and "one-way tile" in text
