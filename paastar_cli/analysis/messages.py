"""Every message a finding, a change or a verdict prints, in one place.

Style (a test walks every template here and every rejection template of the filters):

* cells are written ``x,y`` (columns from the left, rows from the top, 0-based), platforms
  ``x0..x1,y``, never ``(x, y)``;
* a message says what is wrong and, where there is one, what to change: the numbers a jump
  misses by, the flag that would decide an unknown;
* one sentence in lower case (the rule id and name come before it in every format).

The search's rejections (``Reject`` templates in ``paastar_cli/search/filters/``) render
cells as Python tuples; :func:`xy_text` rewrites them as ``x,y`` wherever one reaches a
user, so the search's hot loop and its own tests stay as they are.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

TEMPLATES: dict[str, str] = {
    # PAA001 / PAA005 for the goal
    "goal-unreachable": "goal {goal} cannot be reached from the spawn {spawn}{because}",
    "goal-unknown": "unknown whether goal {goal} can be reached from the spawn {spawn}: a search "
    "stopped at --max-states; raise --max-states, or use --engine fast (it never stops early)",
    # PAA002
    "softlock": "soft-lock: platform {platform} can be reached from the spawn, but {target} cannot "
    "be reached from it; give the player a way back or out",
    "softlock-unknown": "unknown whether {target} can be reached from platform {platform}: a search "
    "stopped at --max-states; raise --max-states, or use --engine fast",
    # PAA005 under a stepped profile: its search plays a family of input programs, which
    # proves what it reaches and nothing about the rest (README, "Profiles stepped like the game")
    "goal-unknown-stepped": "goal {goal} is not reached from the spawn {spawn} by any input program "
    "the stepped search of {profile} tries (run-ups, jump holds and air steering from every platform "
    "reached); that family is not every program a player can press, so this is unknown, not proved "
    "unreachable",
    "softlock-unknown-stepped": "possible soft-lock: no input program the stepped search of {profile} "
    "tries leads from platform {platform} to {target} (unknown, not proved)",
    "platform-unknown-stepped": "platform {platform} is not reached by any input program the stepped "
    "search of {profile} tries (unknown, not proved unreachable)",
    # PAA003 / PAA005 for a platform
    "platform-unreachable": "platform {platform} cannot be reached from {origin}{because}",
    "platform-unknown": "unknown whether platform {platform} can be reached: a search stopped at "
    "--max-states; raise --max-states, or use --engine fast",
    # The clause that explains PAA001 and PAA003
    "because-jump": "; on {route} the {kind} from {take_off} to {landing} fails: {reason}",
    "because-enclosed": "; there is no route to it even ignoring physics: it is walled in",
    # PAA004
    "impossible-jump": "impossible {kind} from {take_off} to {landing}: {reason} ({filter})",
    # PAA006
    "replay-failed": "replay failed: the model reaches {what} from {start}, but the simulator could "
    "not fly that path: {why}; check the jump there, or ask for slack with --margin",
    "replay-diverged": "{reason} ({time:.2f} s into the replay)",
    "replay-missing": "there was no path to replay ({status})",
    # paastar diff
    "diff-goal-lost": "goal {goal} was reachable and is {status} now",
    "diff-goal-new-level": "goal {goal} is {status} (new level)",
    "diff-goal-fixed": "goal {goal} is reachable now",
    "diff-platform-lost": "platform {platform} {was} and cannot be reached now",
    "diff-platform-fixed": "platform {platform} can be reached now",
    "diff-softlock-new": "soft-lock: platform {platform} traps the player ({when})",
    "diff-softlock-fixed": "soft-lock at platform {platform} is gone",
}

_TUPLE = re.compile(r"\((-?\d+), (-?\d+)\)")
_IN_LIST = re.compile(r"\((-?\d+), (-?\d+)\), (?=\(-?\d+, -?\d+\))")  # a cell another follows


def xy(cell: Sequence[int]) -> str:
    """A cell as a message writes it.

    >>> xy((3, 12))
    '3,12'
    """
    return f"{int(cell[0])},{int(cell[1])}"


def xy_text(text: str | None) -> str | None:
    """``text`` with every ``(x, y)`` written ``x,y``.

    A list of cells is joined with ``;`` so that it still reads as a list:

    >>> xy_text("the arc from (1, 3) over (3, 0) is blocked at (5, 5)")
    'the arc from 1,3 over 3,0 is blocked at 5,5'
    >>> xy_text("marker pixels at (4, 32), (5, 32) and 13 more")
    'marker pixels at 4,32; 5,32 and 13 more'
    """
    if text is None:
        return None
    return _TUPLE.sub(r"\1,\2", _IN_LIST.sub(r"\1,\2; ", text))


def message(name: str, **values: object) -> str:
    """The template ``name`` filled in; cell tuples become ``x,y``, strings are cleaned with
    :func:`xy_text`."""
    clean: dict[str, object] = {}
    for k, v in values.items():
        if isinstance(v, tuple) and len(v) == 2 and all(isinstance(c, int) for c in v):
            clean[k] = xy(v)
        elif isinstance(v, str):
            clean[k] = xy_text(v)
        else:
            clean[k] = v
    return TEMPLATES[name].format(**clean)
