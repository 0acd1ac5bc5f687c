"""What an edit did to a level's reachability (``paastar diff``): the review question
"what did this change break?".

Both versions are checked with the same settings, then compared cell by cell: platforms
move, split and merge between versions, so a platform of the new version is matched to the
old platforms whose standing cells it shares.

* **Regressions** (they fail the run when their category is in ``--fail-on``): the goal was
  reachable and is not any more; a platform that was reachable (or did not exist) cannot be
  reached now; a place that was not a soft-lock (or did not exist) is one now.
* **Improvements** are listed too, so a reviewer sees the whole effect of the edit.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..levels.model import Cell
from .levelcheck import CheckReport, PlatformStatus
from .rules import RULES, Rule


@dataclass(frozen=True)
class Change:
    """One difference between two versions: a regression or an improvement, with its rule."""

    rule: Rule
    kind: str  # "regression" | "improvement"
    message: str
    cell: Cell


@dataclass
class LevelDiff:
    """The changes between the check of an old version (None: a new level) and a new one."""

    old: CheckReport | None  # None: the level is new
    new: CheckReport
    changes: list[Change] = field(default_factory=list)

    @property
    def regressions(self) -> list[Change]:
        """What the edit broke."""
        return [c for c in self.changes if c.kind == "regression"]

    @property
    def improvements(self) -> list[Change]:
        """What the edit fixed."""
        return [c for c in self.changes if c.kind == "improvement"]

    def failing(self, fail_on: tuple[str, ...]) -> bool:
        """A regression of a ``fail_on`` category."""
        if "none" in fail_on:
            return False
        return any(c.rule.category in fail_on for c in self.regressions)


def _cell_status(report: CheckReport) -> dict[Cell, PlatformStatus]:
    return {c: ps for ps in report.platforms if ps.assessed for c in ps.platform.cells}


def _was(old_cells: dict[Cell, PlatformStatus], ps: PlatformStatus, attr: str) -> bool | None:
    """The old value of ``attr`` over the new platform's cells: True if any matched old
    platform had it, False if matched platforms all lacked it, None if nothing matched."""
    values = [getattr(old_cells[c], attr) for c in ps.platform.cells if c in old_cells]
    if not values:
        return None
    return any(v is True for v in values)


def diff_reports(old: CheckReport | None, new: CheckReport) -> LevelDiff:
    """``old`` None means the level did not exist before: every problem it has is new."""
    d = LevelDiff(old, new)
    old_goal = old.goal_status if old is not None else "reachable"
    if old_goal == "reachable" and new.goal_status in ("unreachable", "unknown"):
        g = new.goal
        assert g is not None
        d.changes.append(
            Change(
                RULES["PAA001"],
                "regression",
                f"goal {g[0]},{g[1]} was reachable and is {new.goal_status} now"
                if old is not None
                else f"goal {g[0]},{g[1]} is {new.goal_status} (new level)",
                g,
            )
        )
    elif old_goal in ("unreachable", "unknown") and new.goal_status == "reachable":
        g = new.goal
        assert g is not None
        d.changes.append(Change(RULES["PAA001"], "improvement", f"goal {g[0]},{g[1]} is reachable now", g))

    old_cells = _cell_status(old) if old is not None else {}
    new_cells = _cell_status(new)
    for ps in new.platforms:
        if not ps.assessed:
            continue
        p = ps.platform
        anchor = p.ledges[0] if p.ledges else (p.x0, p.y)
        was_reachable = _was(old_cells, ps, "reachable")
        if ps.reachable is False and was_reachable is not False:
            what = "was reachable" if was_reachable else "is new"
            d.changes.append(
                Change(RULES["PAA003"], "regression", f"platform {p.label} {what} and cannot be reached now", anchor)
            )
        elif ps.reachable and was_reachable is False:
            d.changes.append(Change(RULES["PAA003"], "improvement", f"platform {p.label} can be reached now", anchor))
        was_softlock = _was(old_cells, ps, "softlock")
        if ps.softlock and not was_softlock:
            what = "a new platform" if was_softlock is None else "now"
            d.changes.append(
                Change(RULES["PAA002"], "regression", f"soft-lock: platform {p.label} traps the player ({what})", anchor)
            )
    for ps in old.platforms if old is not None else ():
        if ps.softlock:
            still = [new_cells[c].softlock for c in ps.platform.cells if c in new_cells]
            if not any(v is True for v in still):
                p = ps.platform
                d.changes.append(
                    Change(RULES["PAA002"], "improvement", f"soft-lock at platform {p.label} is gone", (p.x0, p.y))
                )
    return d
