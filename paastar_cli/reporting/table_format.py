"""``--format table`` (the default): a verdict line and Rich tables, for a person."""

from __future__ import annotations

import os
from typing import TextIO

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from ..analysis.messages import xy_text
from ..analysis.route import RouteReport


def console_for(out: TextIO) -> Console:
    """A Rich console on ``out``. Piped into a file or a CI log, Rich would assume 80
    columns and squeeze the tables; there we use 160 unless COLUMNS says otherwise."""
    width = None
    isatty = getattr(out, "isatty", lambda: False)
    if not isatty() and not os.environ.get("COLUMNS"):
        width = 160
    return Console(file=out, highlight=False, soft_wrap=False, width=width)


def route(report: RouteReport, out: TextIO) -> None:
    """``paastar path``: the verdict, the PAA* path, plain A*'s impossible jumps, the replay."""
    con = console_for(out)
    style = "green" if report.paastar.found else "yellow" if report.paastar.status == "unknown" else "red"
    con.print(f"[bold {style}]{report.verdict}[/]")
    if report.paastar.found:
        name = f"{report.stepped} route" if getattr(report, "stepped", None) else "PAA* path"
        table = Table(title=f"{name} in {report.source}", title_justify="left")
        table.add_column("step", justify="right")
        table.add_column("cell")
        table.add_column("state")
        table.add_column("jump origin")
        for i, s in enumerate(report.paastar.steps):
            origin = "" if s.state == "grounded" else f"{s.origin[0]},{s.origin[1]}"
            table.add_row(str(i), f"{s.x},{s.y}", s.state, origin)
        con.print(table)
    a = report.astar
    if a.found:
        con.print(
            f"plain A*: {len(a.steps)} cells, cost {a.cost:.1f}, "
            f"{len(report.impossible_jumps)} impossible jump(s)"
        )
    else:
        con.print(f"plain A*: no path ({a.status}), not even ignoring physics")
    if report.impossible_jumps:
        table = Table(title="impossible jumps on the plain A* path", title_justify="left")
        table.add_column("take-off")
        table.add_column("landing")
        table.add_column("filter")
        table.add_column("reason")
        for j in report.impossible_jumps:
            table.add_row(
                f"{j.take_off[0]},{j.take_off[1]}",
                f"{j.landing[0]},{j.landing[1]}",
                j.miss_filter or j.filter,
                xy_text(j.miss or j.reason) or "",
            )
        con.print(table)
    v = report.verify.to_json() if report.verify is not None else None
    if v is not None:
        if v.get("executed") and v.get("engine") == "stepped":
            con.print(f"[green]verified:[/] the route's input script, replayed alone tick by tick, lands "
                      f"{v.get('flights_landed', 0)} flight(s) where the route chained them and reaches the goal "
                      f"({v['inputs']['ticks']} ticks)")
        elif v.get("executed"):
            con.print(f"[green]verified:[/] the simulator executes the PAA* path ({len(v.get('jumps', []))} air time(s))")
            for j in v.get("jumps", []):
                if j.get("margin"):
                    con.print(f"  jump {j['margin']['message']}")
        else:
            d = v.get("divergence") or {}
            where = f" at {d['cell'][0]},{d['cell'][1]} after {d.get('time', 0):.2f} s" if d else ""
            con.print(f"[red]not verified:[/] {d.get('reason') or v.get('reason')}{where}")
    p = report.paastar
    if getattr(report, "stepped", None):
        route = f"{len(p.steps)} cells" if p.found else "none"
        con.print(f"[dim]stepped route: {route}; plain A*: {a.expanded:,} states in {a.time_ms:.1f} ms[/]")
        return
    con.print(
        f"[dim]PAA*: {p.expanded:,} states expanded in {p.time_ms:.1f} ms; plain A*: "
        f"{a.expanded:,} in {a.time_ms:.1f} ms; collision grid {report.precompute_ms:.2f} ms[/]"
    )


# The table lists this many reachable pairs (``--pairs full`` lists them all).
PAIRS_SHOWN = 12
# A level with at most this many ledge groups gets the groups table (JSON always has them).
GROUPS_SHOWN = 40


def pairs_line(rel, source: str) -> str:
    """All-pairs mode: how many ordered ledge pairs are reachable, in how many groups of
    mutually reachable ledges and group-to-group edges, and the first :data:`PAIRS_SHOWN`
    pairs ("+N more" beyond).

    >>> from paastar_cli.analysis.reachability import from_pairs
    >>> pairs_line(from_pairs([(1, 2), (3, 4)], [((1, 2), (3, 4))]), "a.txt")
    'a.txt: 1 of 2 ordered ledge pairs reachable (2 groups, 1 group edge): 1,2 -> 3,4'
    """
    ledges = len(rel.ledges)
    total = ledges * (ledges - 1)
    count = rel.pair_count
    ng, ne = len(rel.groups), len(rel.edges)
    head = (f"{source}: {count} of {total} ordered ledge pairs reachable "
            f"({ng} group{'s' * (ng != 1)}, {ne} group edge{'s' * (ne != 1)})")
    if not count:
        return head
    shown: list[str] = []
    for a, b in rel.pairs():
        if len(shown) == PAIRS_SHOWN:
            break
        shown.append(f"{a[0]},{a[1]} -> {b[0]},{b[1]}")
    more = count - len(shown)
    return f"{head}: {', '.join(shown)}" + (f", +{more} more (--pairs full lists all)" if more > 0 else "")


def _groups_table(rel, source: str) -> Table:
    """The ledge groups (mutually reachable ledges) and the groups each reaches directly."""
    t = Table(title=f"ledge groups in {source} (a group reaches the groups it names, and theirs)",
              title_justify="left")
    t.add_column("group", justify="right")
    t.add_column("ledges")
    t.add_column("reaches")
    direct: dict[int, list[int]] = {}
    for i, j in rel.edges:
        direct.setdefault(i, []).append(j)
    for g, members in enumerate(rel.groups):
        t.add_row(str(g), " ".join(f"{rel.ledges[i][0]},{rel.ledges[i][1]}" for i in members),
                  " ".join(str(j) for j in direct.get(g, ())) or "-")
    return t


def _write_pairs(rel, source: str, out: TextIO) -> None:
    """``--pairs full``: every reachable ordered pair, one a line, streamed."""
    out.write(f"reachable ledge pairs in {source}:\n")
    chunk: list[str] = []
    for a, b in rel.pairs():
        chunk.append(f"  {a[0]},{a[1]} -> {b[0]},{b[1]}\n")
        if len(chunk) >= 4096:
            out.write("".join(chunk))
            chunk.clear()
    out.write("".join(chunk))


def _goal_text(r) -> str:
    text = {
        "reachable": "[green]reachable[/]",
        "unreachable": "[red]UNREACHABLE[/]",
        "unknown": "[yellow]unknown[/]",
        "no-goal": "[dim]no goal[/]",
    }[r.goal_status]
    region = getattr(r, "goal_region", None)
    if region is not None and region.cell is None:
        text += f" ({escape(region.label)})"  # a region goal says which: column:200, edge:top
    return text


def check(results, summary, out: TextIO) -> None:
    """``paastar check``: one summary row per file, then each file's findings and replays."""
    con = console_for(out)
    reports = [r.report for r in results if r.report is not None]
    errors = [(r.path, r.error, getattr(r, "profile", None)) for r in results if r.report is None]
    # Several profiles (--profile repeated): a profile column, and each title names it. A run
    # under one profile has neither, so its output is what it always was.
    several = any(getattr(r, "profile", None) is not None for r in results)
    table = Table(title="paastar check", title_justify="left")
    columns = [("file", "left"), ("size", "right"), ("ledges", "right"), ("reachable", "right"),
               ("unreachable", "right"), ("soft-locks", "right"), ("goal", "left"), ("time", "right")]
    if several:
        columns.insert(1, ("profile", "left"))
    # The file name never folds or truncates: it is what a person searches for.
    for col, justify in columns:
        table.add_column(col, justify=justify, no_wrap=col == "file", overflow="fold")  # type: ignore[arg-type]
    # One row per check in the run's order (files, and each file's profiles as given): a
    # check in error keeps its place rather than trailing the table.
    for res in results:
        r = res.report
        if r is None:
            table.add_row(res.path, *([escape(getattr(res, "profile", None) or "")] if several else []),
                          "", "", "", "", "", "[red]error[/]", "")
            continue
        assessed = [ps for ps in r.platforms if ps.assessed]
        reach = sum(1 for ps in assessed if ps.reachable)
        unreach = sum(1 for ps in assessed if ps.reachable is False)
        soft = sum(1 for ps in assessed if ps.softlock)
        table.add_row(
            r.source,
            *([escape(r.profile or "")] if several else []),
            f"{r.width}x{r.height}",
            str(len(r.ledges)),
            f"{reach}/{len(assessed)}",
            f"[red]{unreach}[/]" if unreach else "0",
            f"[red]{soft}[/]" if soft else "0",
            _goal_text(r),
            f"{r.stats.get('engine_ms', 0.0):.0f} ms" if getattr(summary, "timings", True) else "",
        )
    con.print(table)  # load errors went to stderr as they happened, one line each
    if several:
        _by_profile(con, reports, errors)
    for r in reports:
        if not r.findings:
            continue
        t = Table(title=f"findings in {r.source}{_under(r)}", title_justify="left")
        t.add_column("rule")
        t.add_column("cell")
        t.add_column("message")
        for f in r.findings:
            style = {"error": "red", "warning": "yellow", "note": "dim"}[f.rule.level]
            t.add_row(f"[{style}]{f.rule.id} {f.rule.name}[/]", f"{f.cell[0]},{f.cell[1]}", f.message)
        con.print(t)
    full = getattr(summary, "pairs", "groups") == "full"
    for r in reports:
        rel = r.reachability
        if rel is not None:
            if len(rel.groups) <= GROUPS_SHOWN or full:
                con.print(_groups_table(rel, r.source + _under(r)))
            con.print(pairs_line(rel, r.source + _under(r)), soft_wrap=True)
            if full:
                con.file.flush()
                _write_pairs(rel, r.source, out)
    for r in reports:
        _suggestions(con, r)
    for r in reports:
        v = r.verify
        if v is None:
            continue
        ok = v.executed == v.paths
        style = "green" if ok else "red"
        con.print(f"[{style}]{r.source}{_under(r)}: the simulator executes {v.executed} of {v.paths} path(s) behind the verdicts[/]"
                  + (f" ({v.skipped} not replayed)" if v.skipped else "")
                  + "".join(f"; {n} not replayed: they use {m}, which the simulator does not model yet"
                            for m, n in getattr(v, "unsimulated", ())))
        for f in v.failed[:10]:
            why = f.divergence.reason if f.divergence is not None else f.reason
            con.print(f"  {f.start[0]},{f.start[1]} -> {f.goal[0]},{f.goal[1]}: {why}")
    failed = sum(1 for r in reports if r.failing)
    fail_on = ",".join(summary.fail_on) or "none"
    what = "check(s) of a file under a profile" if several else "file(s)"
    if failed or errors:
        con.print(f"[bold red]{failed} of {len(reports) + len(errors)} {what} fail "
                  f"(--fail-on {fail_on}); {len(errors)} could not be checked[/]")
    else:
        con.print(f"[bold green]all {len(reports)} {what} pass (--fail-on {fail_on})[/]")


def _under(r) -> str:
    """`` under profile big`` for a report of a run under several profiles, else ``""``."""
    return f" under profile {escape(r.profile)}" if getattr(r, "profile", None) is not None else ""


def _by_profile(con: Console, reports, errors=()) -> None:
    """Several profiles: per file, the goal and every platform (of every profile's body) whose
    verdict differs between the profiles, with the profiles that reach it and those that do
    not. A check in error (``errors``: path, message, profile) is compared with nothing, so
    the closing line never claims "every profile" when one of them could not be checked."""
    by_file: dict[str, list] = {}
    for r in reports:
        by_file.setdefault(r.source, []).append(r)
    t = Table(title="what each profile reaches (where they differ)", title_justify="left")
    for c in ("file", "target", "reached by", "not reached by"):
        t.add_column(c, no_wrap=c == "file")
    rows = 0
    for source, rs in by_file.items():
        if len(rs) < 2:
            continue
        targets: dict[str, dict[str, str]] = {}  # target -> profile -> verdict
        for r in rs:
            if r.goal_status != "no-goal":
                targets.setdefault(f"goal {r.goal_label}", {})[r.profile] = r.goal_status
            for ps in r.platforms:
                if not ps.assessed:
                    continue
                p = ps.platform
                verdict = "reachable" if ps.reachable else "unknown" if ps.reachable is None else "unreachable"
                targets.setdefault(f"platform {p.x0}..{p.x1},{p.y}", {})[r.profile] = verdict
        for target, verdicts in targets.items():
            # a platform is where the body stands, so a larger body has other platforms:
            # compare only the targets every profile has (the goal always)
            if len(set(verdicts.values())) < 2 or len(verdicts) < len(rs):
                continue
            yes = [p for p, v in verdicts.items() if v == "reachable"]
            no = [f"{p}" + ("" if v == "unreachable" else f" ({v})") for p, v in verdicts.items() if v != "reachable"]
            t.add_row(source, target, escape(", ".join(yes) or "none"), f"[red]{escape(', '.join(no))}[/]")
            rows += 1
    failed = [(path, profile) for path, _message, profile in errors if profile is not None]
    compared = any(len(rs) >= 2 for rs in by_file.values())
    if rows:
        con.print(t)
    elif not compared:
        pass  # no file has two profiles' checks to compare
    elif not failed:
        con.print("every profile reaches the same targets")
    else:
        con.print("the profiles that were checked reach the same targets", soft_wrap=True)
    if failed:
        con.print("[yellow]not compared (could not be checked): "
                  + escape(", ".join(f"{profile} on {path}" for path, profile in failed)) + "[/]", soft_wrap=True)


def _route_text(route) -> str:
    """``11,7 -> 12,5 -> 13,2`` (long routes keep their ends)."""
    cells = [f"{x},{y}" for x, y in route]
    if len(cells) > 8:
        cells = cells[:4] + ["..."] + cells[-3:]
    return " -> ".join(cells)


def _suggestions(con: Console, r) -> None:
    """``--suggest``: per searched finding its ranked edits, what they fix, the route they
    open and whether the simulator flew it; or how far the search went."""
    searched = [(f, r.repair_of(i)) for i, f in enumerate(r.findings) if r.repair_of(i) is not None]
    if not searched:
        note = getattr(r, "repair_note", "")
        if note:
            con.print(f"[yellow]{r.source}{_under(r)}: no suggestions: {note}[/]", soft_wrap=True)
        return
    t = Table(title=f"suggested repairs in {r.source}", title_justify="left")
    for c in ("finding", "#", "edits (x,y from -> to)", "fixes", "route it opens", "verified"):
        t.add_column(c)
    for f, res in searched:
        name = f"{f.rule.id} {f.cell[0]},{f.cell[1]}"
        if not res.suggestions:
            t.add_row(name, "", f"[yellow]{res.message}[/]", "", "", "")
            continue
        for k, sug in enumerate(res.suggestions, 1):
            t.add_row(
                name if k == 1 else "", str(k), sug.describe(), ", ".join(sug.fixes), _route_text(sug.route),
                "[green]yes[/]" if sug.verified else "[red]no[/]",
            )
    con.print(t)


def diff(result, out: TextIO) -> None:
    """``paastar diff``: the regressions and improvements, then the verdict."""
    d, fail_on = result.diff, result.fail_on
    con = console_for(out)
    old = d.old.source if d.old is not None else "(new level)"
    if not d.changes:
        con.print(f"[green]no change in reachability[/] between {old} and {d.new.source}")
        return
    t = Table(title=f"{old} -> {d.new.source}", title_justify="left")
    t.add_column("change")
    t.add_column("rule")
    t.add_column("cell")
    t.add_column("message")
    for c in [*d.regressions, *d.improvements]:
        style = "red" if c.kind == "regression" else "green"
        t.add_row(f"[{style}]{c.kind}[/]", f"{c.rule.id} {c.rule.name}", f"{c.cell[0]},{c.cell[1]}", c.message)
    con.print(t)
    verdict = "[bold red]fails[/]" if d.failing(fail_on) else "[bold green]passes[/]"
    con.print(f"{len(d.regressions)} regression(s), {len(d.improvements)} improvement(s): {verdict} (--fail-on {','.join(fail_on)})")


def write(results, summary, out: TextIO) -> None:
    """The reporter protocol (see :mod:`paastar_cli.reporting`)."""
    if summary.command == "check":
        check(results, summary, out)
    elif summary.command == "path":
        route(results[0].report, out)
    else:
        diff(results[0], out)
