"""Build and write the static site of ``paastar check --html DIR``.

The site is plain HTML and one stylesheet: no scripts, no web fonts, no remote URLs (a
``<meta>`` Content-Security-Policy forbids them, so a browser refuses any that slipped in).

Layout::

    DIR/index.html                  one row per level, in the order the levels were given
    DIR/style.css
    DIR/levels/NNN-<name>.html      one page per level (NNN: its position, so names are unique)
    DIR/img/NNN-<name>.png          the annotated picture (paastar check --image)
    DIR/img/NNN-<name>.thumb.png    its thumbnail for the index
    DIR/.paastar-report             marks DIR as a report paastar may replace

Writing is whole or not at all: the site is built in a temporary folder beside ``DIR`` and
renamed into place. An existing ``DIR`` is replaced only when it is empty or a previous
paastar report (it has the marker file); anything else is refused, as is a ``DIR`` that holds
one of the levels being checked — nothing the user gave is ever overwritten.
"""

from __future__ import annotations

import html
import io
import os
import re
import shutil
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from PIL import Image

from ...analysis.rules import RULES
from ...errors import UsageError

if TYPE_CHECKING:
    from ...analysis.levelcheck import CheckReport

MARKER = ".paastar-report"
THUMB_WIDTH = 200  # px: the index's thumbnails
THUMB_HEIGHT = 100
_CSP = "default-src 'none'; img-src 'self'; style-src 'self'"


class SiteError(UsageError):
    """The site cannot be written where asked (the message says why)."""


@dataclass(frozen=True)
class LevelPage:
    """One level of the run: its report (a
    :class:`~paastar_cli.analysis.levelcheck.CheckReport`) and its annotated picture as PNG
    bytes, or the one-line error that kept it from being checked."""

    source: str
    report: CheckReport | None = None
    picture: bytes | None = None
    error: str | None = None
    warnings: tuple[str, ...] = ()
    profile: str | None = None  # a run under several profiles: one page per level and profile

    @property
    def name(self) -> str:
        """The level as a page names it: its source, and the profile in a run of several."""
        return self.source if self.profile is None else f"{self.source} — profile {self.profile}"


# Small helpers --------------------------------------------------------------------------


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _cell(c) -> str:
    return f"{int(c[0])},{int(c[1])}" if c is not None else "–"


def _slug(source: str, index: int) -> str:
    stem = Path(source).name or "level"  # with its suffix: clean.txt and clean.png differ
    stem = re.sub(r"[^A-Za-z0-9._-]+", "-", stem).strip("-.") or "level"
    return f"{index + 1:03d}-{stem[:60]}"


def verdict(page: LevelPage) -> tuple[str, str]:
    """(css class, text) of a level's verdict."""
    if page.report is None:
        return "error", "error"
    r = page.report
    if r.failing:
        return "fail", "fails"
    if any(f.rule.id == "PAA005" for f in r.findings):
        return "unknown", "passes, with unknowns"
    if r.findings:
        return "warn", "passes, with findings"
    return "ok", "passes"


def _counts(report) -> dict[str, int]:
    return {rid: sum(1 for f in report.findings if f.rule.id == rid) for rid in RULES}


def _page(title: str, body: str, css: str) -> str:
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        f"<meta http-equiv=\"Content-Security-Policy\" content=\"{_CSP}\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        f"<title>{_e(title)}</title>\n<link rel=\"stylesheet\" href=\"{css}\">\n"
        f"</head>\n<body>\n{body}\n</body>\n</html>\n"
    )


def _thumbnail(png: bytes) -> bytes:
    with Image.open(io.BytesIO(png)) as opened:
        im = opened.convert("RGB")
        im.thumbnail((THUMB_WIDTH, THUMB_HEIGHT), Image.Resampling.LANCZOS)
        out = io.BytesIO()
        im.save(out, format="PNG")
        return out.getvalue()


def _size(png: bytes) -> tuple[int, int]:
    with Image.open(io.BytesIO(png)) as im:
        return im.size


# Pages ----------------------------------------------------------------------------------


def _run_size(pages: Sequence[LevelPage]) -> str:
    """``3 levels``, or under several profiles ``1 level under 2 profiles (a, b): 2 checks``:
    a page is one check (a level under a profile), so the levels are counted by source."""
    def plural(n: int, word: str) -> str:
        return f"{n} {word}{'s' if n != 1 else ''}"

    profiles = list(dict.fromkeys(p.profile for p in pages if p.profile is not None))
    if not profiles:
        return plural(len(pages), "level")
    levels = len(dict.fromkeys(p.source for p in pages))
    return (f"{plural(levels, 'level')} under {plural(len(profiles), 'profile')} ({_e(', '.join(profiles))}): "
            f"{plural(len(pages), 'check')}")


def _index(pages: Sequence[LevelPage], slugs: list[str], thumbs: dict[int, tuple[int, int]], fail_on) -> str:
    n_fail = sum(1 for p in pages if p.report is not None and p.report.failing)
    n_err = sum(1 for p in pages if p.report is None)
    n_find = sum(len(p.report.findings) for p in pages if p.report is not None)
    head = "".join(f"<th scope=\"col\" title=\"{_e(r.name)}\">{_e(rid)}</th>" for rid, r in RULES.items())
    rows = []
    for i, (page, slug) in enumerate(zip(pages, slugs, strict=False)):
        cls, text = verdict(page)
        link = f"levels/{slug}.html"
        if i in thumbs:
            w, h = thumbs[i]
            thumb = (
                f"<a href=\"{link}\"><img src=\"img/{slug}.thumb.png\" width=\"{w}\" "
                f"height=\"{h}\" alt=\"picture of {_e(page.name)}\"></a>"
            )
        else:
            thumb = ""
        if page.report is None:
            counts = f"<td colspan=\"{len(RULES) + 1}\" class=\"msg\">{_e(page.error)}</td>"
        else:
            c = _counts(page.report)
            counts = f"<td>{_e(page.report.goal_status)}</td>" + "".join(
                f"<td class=\"n{' zero' if c[r] == 0 else ''}\">{c[r]}</td>" for r in RULES
            )
        rows.append(
            f"<tr><td class=\"file\"><a href=\"{link}\">{_e(page.name)}</a></td>"
            f"<td><span class=\"badge {cls}\">{_e(text)}</span></td>{counts}"
            f"<td class=\"thumb\">{thumb}</td></tr>"
        )
    legend = "".join(
        f"<li><b>{_e(rid)}</b> {_e(r.name)}: {_e(r.summary)}</li>" for rid, r in RULES.items()
    )
    body = (
        "<header><h1>paastar check</h1>"
        f"<p class=\"summary\">{_run_size(pages)}: "
        f"{n_fail} failing, {n_err} not checked (errors), {n_find} finding{'s' if n_find != 1 else ''}; "
        f"fail on: {_e(', '.join(fail_on) or 'none')}</p></header>\n<main>\n"
        "<table class=\"levels\"><thead><tr><th scope=\"col\">level</th><th scope=\"col\">verdict</th>"
        f"<th scope=\"col\">goal</th>{head}<th scope=\"col\">picture</th></tr></thead>\n<tbody>\n"
        + "\n".join(rows)
        + f"\n</tbody></table>\n<h2>Rules</h2><ul class=\"rules\">{legend}</ul>\n</main>"
    )
    return _page("paastar check", body, "style.css")


def _jump_table(jumps) -> str:
    if not jumps:
        return ""
    rows = "".join(
        "<tr>"
        f"<td>{_cell(j.take_off)}</td><td>{_cell(j.landing)}</td><td>{_cell(j.at)}</td>"
        f"<td><code>{_e(j.miss_filter or j.filter)}</code></td>"
        f"<td>{_e(j.miss or j.reason)}</td></tr>"
        for j in jumps
    )
    return (
        "<table class=\"jumps\"><thead><tr><th>take-off</th><th>landing</th><th>rejected at</th>"
        f"<th>filter</th><th>numbers</th></tr></thead><tbody>{rows}</tbody></table>"
    )


def _finding_rows(report) -> str:
    rows = []
    for f in report.findings:
        detail = ""
        if f.jump is not None:
            detail = _jump_table([f.jump])
        elif f.explanation is not None:
            e = f.explanation
            what = (
                "no route even ignoring physics"
                if e.enclosed
                else f"plain A* route {_cell(e.start)} → {_cell(e.target)}, {len(e.route)} cells"
            )
            detail = f"<p class=\"detail\">{_e(what)}</p>"
        rows.append(
            f"<tr class=\"{_e(f.rule.level)}\"><td><b>{_e(f.rule.id)}</b><br>"
            f"<span class=\"name\">{_e(f.rule.name)}</span></td>"
            f"<td>{_e(f.rule.level)}</td><td>{_cell(f.cell)}</td>"
            f"<td>{_profile_tag(f)}{_e(f.message)}{detail}</td></tr>"
        )
    return "\n".join(rows)


def _profile_tag(f) -> str:
    """A finding of a run under several profiles names its profile."""
    profile = getattr(f, "profile", None)
    return "" if profile is None else f"<b class=\"profile\">[profile {_e(profile)}]</b> "


def _verify_section(v: dict | None) -> str:
    if not v:
        return ""
    items = (
        f"<p>{v.get('paths', 0)} path(s) replayed in the simulator: {v.get('executed', 0)} "
        f"executed, {v.get('aligned', 0)} aligned, {len(v.get('failed', []))} failed"
        + (f", {v['skipped']} skipped" if v.get("skipped") else "")
        + ".</p>"
    )
    fails = "".join(
        f"<li>{_cell(f['from'])} → {_cell(f['to'])}: "
        f"{_e((f.get('divergence') or {}).get('reason') or f.get('reason', ''))}</li>"
        for f in v.get("failed", [])
    )
    return f"<h2 id=\"verify\">Verification</h2>{items}" + (f"<ul>{fails}</ul>" if fails else "")


def _level(page: LevelPage, slug: str, index: int, total: int, slugs: list[str], size) -> str:
    cls, text = verdict(page)
    nav = ["<a href=\"../index.html\">all levels</a>"]
    if index > 0:
        nav.append(f"<a href=\"{slugs[index - 1]}.html\" rel=\"prev\">previous</a>")
    if index + 1 < total:
        nav.append(f"<a href=\"{slugs[index + 1]}.html\" rel=\"next\">next</a>")
    parts = [
        f"<nav>{' · '.join(nav)}</nav>",
        f"<header><h1>{_e(page.name)}</h1><p><span class=\"badge {cls}\">{_e(text)}</span></p></header>",
        "<main>",
    ]
    for w in page.warnings:
        parts.append(f"<p class=\"level-warning\">warning: {_e(w)}</p>")
    r = page.report
    if r is None:
        parts.append(f"<p class=\"msg\">error: {_e(page.error)}</p>")
    else:
        facts = [
            ("size", f"{r.width}×{r.height} cells"),
            ("mode", r.mode),
            ("engine", r.engine),
            ("spawn", _cell(r.spawn)),
            ("goal", f"{_cell(r.goal)} ({r.goal_status})"),
            ("platforms", str(sum(1 for p in r.platforms if p.assessed))),
            ("ledges", str(len(r.ledges))),
        ]
        parts.append(
            "<dl class=\"facts\">"
            + "".join(f"<dt>{_e(k)}</dt><dd>{_e(v)}</dd>" for k, v in facts)
            + "</dl>"
        )
        if size is not None:
            w, h = size
            parts.append(
                f"<figure><img src=\"../img/{slug}.png\" width=\"{w}\" height=\"{h}\" "
                f"alt=\"{_e(page.source)} with its findings drawn on it\"></figure>"
            )
        parts.append(f"<h2 id=\"findings\">Findings ({len(r.findings)})</h2>")
        if r.findings:
            parts.append(
                "<table class=\"findings\"><thead><tr><th>rule</th><th>level</th><th>cell</th>"
                f"<th>message</th></tr></thead><tbody>\n{_finding_rows(r)}\n</tbody></table>"
            )
        else:
            parts.append("<p>No findings.</p>")
        parts.append(_verify_section(None if r.verify is None else r.verify.to_json()))  # type: ignore[attr-defined]
        rel = r.reachability
        if rel is not None:
            # One row per group of mutually reachable ledges and the groups it reaches
            # directly (transitively, theirs too): linear in the answer, where the pair list
            # was quadratic in the ledges (issue 13; JSON --pairs full lists the pairs).
            direct: dict = {}
            for i, j in rel.edges:
                direct.setdefault(i, []).append(j)
            rows = "".join(
                f"<tr><td class=\"n\">{g}</td><td>{' '.join(_cell(rel.ledges[i]) for i in members)}</td>"
                f"<td>{' '.join(str(j) for j in direct.get(g, ())) or '-'}</td></tr>"
                for g, members in enumerate(rel.groups)
            )
            parts.append(
                f"<h2 id=\"pairs\">Reachable ledge pairs ({rel.pair_count})</h2>"
                f"<p>{len(rel.groups)} group(s) of mutually reachable ledges; a group reaches the "
                "groups it names and, through them, theirs.</p>"
                "<table class=\"pairs\"><thead><tr><th>group</th><th>ledges</th>"
                f"<th>reaches</th></tr></thead><tbody>{rows}</tbody></table>"
            )
    parts.append("</main>")
    return _page(f"{page.name} — paastar check", "\n".join(parts), "../style.css")


_STYLE = """\
:root { color-scheme: light; --ok: #1e7b34; --fail: #b3261e; --warn: #8a5a00; --unknown: #5a4fcf; }
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 1.5rem;
  color: #1b1b1b; background: #fafafa; }
h1 { font-size: 1.5rem; margin: 0 0 .3rem; word-break: break-all; }
h2 { font-size: 1.15rem; margin-top: 1.6rem; }
nav { margin-bottom: 1rem; }
a { color: #0b57d0; }
table { border-collapse: collapse; background: #fff; margin: .5rem 0; }
th, td { border: 1px solid #d0d0d0; padding: .3rem .55rem; text-align: left; vertical-align: top; }
th { background: #eef0f3; font-weight: 600; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
td.zero { color: #9a9a9a; }
td.thumb img, figure img { display: block; image-rendering: pixelated; border: 1px solid #ccc; }
figure { margin: 1rem 0; overflow-x: auto; }
.badge { display: inline-block; padding: .05rem .5rem; border-radius: .7rem; color: #fff;
  font-weight: 600; white-space: nowrap; }
.badge.ok { background: var(--ok); } .badge.fail, .badge.error { background: var(--fail); }
.badge.warn { background: var(--warn); } .badge.unknown { background: var(--unknown); }
tr.error td:first-child { border-left: 4px solid var(--fail); }
tr.warning td:first-child { border-left: 4px solid var(--warn); }
tr.note td:first-child { border-left: 4px solid #777; }
.name { color: #555; font-size: .85em; }
.msg { color: var(--fail); }
.level-warning { color: var(--warn); }
.detail { margin: .3rem 0 0; color: #444; }
table.jumps { margin-top: .4rem; font-size: .9em; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: .1rem 1rem; }
dl.facts dt { font-weight: 600; } dl.facts dd { margin: 0; }
ul.rules { padding-left: 1.2rem; }
"""


# Building and writing ------------------------------------------------------------------


def build_site(pages: Sequence[LevelPage], folder: Path, fail_on: Sequence[str] = ()) -> None:
    """Write the site's files into the existing, empty ``folder``."""
    slugs = [_slug(p.source if p.profile is None else f"{p.source}-{p.profile}", i) for i, p in enumerate(pages)]
    (folder / "levels").mkdir()
    (folder / "img").mkdir()
    thumbs: dict[int, tuple[int, int]] = {}
    sizes: dict[int, tuple[int, int]] = {}
    for i, (page, slug) in enumerate(zip(pages, slugs, strict=False)):
        if page.picture is None:
            continue
        (folder / "img" / f"{slug}.png").write_bytes(page.picture)
        sizes[i] = _size(page.picture)
        thumb = _thumbnail(page.picture)
        (folder / "img" / f"{slug}.thumb.png").write_bytes(thumb)
        thumbs[i] = _size(thumb)
    for i, (page, slug) in enumerate(zip(pages, slugs, strict=False)):
        text = _level(page, slug, i, len(pages), slugs, sizes.get(i))
        (folder / "levels" / f"{slug}.html").write_text(text, encoding="utf-8")
    (folder / "index.html").write_text(_index(pages, slugs, thumbs, fail_on), encoding="utf-8")
    (folder / "style.css").write_text(_STYLE, encoding="utf-8")
    (folder / MARKER).write_text("written by paastar check --html; replaced by the next run\n")


def check_site_dir(out: Path, inputs: Sequence[Path] = ()) -> None:
    """Refuse, before any work, a ``DIR`` that cannot take the site (see the module doc)."""
    parent = out.absolute().parent
    if not parent.is_dir():
        raise SiteError(f"{out}: cannot write the HTML report: directory {parent} does not exist")
    if out.exists() and not out.is_dir():
        raise SiteError(f"{out}: cannot write the HTML report: it exists and is not a directory")
    root = out.resolve()
    for p in inputs:
        try:
            Path(p).resolve().relative_to(root)
        except ValueError:
            continue
        raise SiteError(f"{out}: refusing to write the HTML report over the level {p}")
    if out.is_dir() and any(out.iterdir()) and not (out / MARKER).is_file():
        raise SiteError(
            f"{out}: refusing to replace a directory that is not empty and not a paastar report"
        )
    if not os.access(parent, os.W_OK | os.X_OK):
        raise SiteError(f"{out}: cannot write the HTML report: directory {parent} is not writable")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_site(
    pages: Sequence[LevelPage],
    out: str | os.PathLike,
    fail_on: Sequence[str] = (),
    inputs: Sequence[Path] = (),
) -> Path:
    """Write the site to ``out``, whole or not at all; returns ``out/index.html``.

    Built in a temporary folder beside ``out``; then renamed to ``out`` (an empty ``out``, or
    a previous report, is moved aside first and deleted after). On any failure the temporary
    folder is removed and ``out`` is left as it was.
    """
    out = Path(out)
    check_site_dir(out, inputs)
    parent = out.absolute().parent
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.tmp-"))
    old: Path | None = None
    try:
        build_site(pages, tmp, fail_on)
        mode = 0o777 & ~_umask()
        os.chmod(tmp, mode)  # mkdtemp makes it 0700; give it a plain mkdir's mode
        for d in (tmp / "levels", tmp / "img"):
            os.chmod(d, mode)
        if out.exists():
            old = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.old-"))
            os.rmdir(old)
            os.rename(out, old)
        try:
            os.rename(tmp, out)
        except BaseException:
            if old is not None:
                os.rename(old, out)  # put the previous report back
                old = None
            raise
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return out / "index.html"
