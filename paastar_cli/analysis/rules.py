"""Stable rule ids for findings, shared by every output format (as sqlfluff's rule codes).

Ids never change meaning; new rules get new ids.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Rule:
    """A finding's stable code, name, SARIF level, ``--fail-on`` category and summary."""

    id: str
    name: str
    level: str  # SARIF-style: error | warning | note
    category: str  # what ``--fail-on`` calls it
    summary: str


RULES: dict[str, Rule] = {
    r.id: r
    for r in (
        Rule("PAA001", "goal-unreachable", "error", "goal", "The goal cannot be reached from the spawn."),
        Rule("PAA002", "softlock", "error", "softlock",
             "A place reachable from the spawn from which the goal can no longer be reached."),
        Rule("PAA003", "unreachable-platform", "warning", "unreachable",
             "A platform that cannot be reached from the spawn (or, without one, from any other ledge)."),
        Rule("PAA004", "impossible-jump", "note", "unreachable",
             "The jump on the closest-looking route that physics forbids, with the numbers."),
        Rule("PAA005", "search-limit", "warning", "unknown",
             "A search hit its limit, or (under a stepped profile) no input program the stepped "
             "search tries reaches the target, so a verdict is unknown rather than unreachable."),
        Rule("PAA006", "replay-failed", "error", "replay",
             "Under --verify: the frame-stepped simulator could not fly a path the model found, "
             "so that 'reachable' verdict is not confirmed."),
    )
}

FAIL_ON_CHOICES = ("goal", "softlock", "unreachable", "replay", "none")
# A replay failure fails the run by default: a verdict the simulator contradicts is not a pass.
DEFAULT_FAIL_ON = ("goal", "softlock", "replay")


def rule(rule_id: str) -> Rule:
    """The rule ``rule_id``; a KeyError naming the known ones otherwise."""
    try:
        return RULES[rule_id]
    except KeyError:
        raise KeyError(f"unknown rule {rule_id!r} (known: {', '.join(RULES)})") from None
