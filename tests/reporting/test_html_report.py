"""``--html DIR``: the static site of a check run. Without a browser: every link and image
resolves inside the site, nothing points outside it, findings carry their numbers, and the
folder is written whole or not at all. In a real headless Chromium (skipped, with the reason,
when none is installed): the index and every level page load with no failed request, no
console error and no network fetch, every image decodes, the screenshots are not blank, and
the findings read the same with JavaScript off."""

from __future__ import annotations

import io
import os
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest
from chromium import Browser, find_chromium
from PIL import Image, UnidentifiedImageError

from paastar_cli.pipeline import CheckOptions, check_file
from paastar_cli.reporting.html import LevelPage, SiteError, write_site
from paastar_cli.reporting.html.site import MARKER

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.txt"))
FAIL_ON = ("goal", "softlock")
ERROR = "examples/broken.txt:3:4: unknown character 'Q' (legend has #, ., S, G)"


def _pages(all_pairs_for: str = "detour.txt") -> list[LevelPage]:
    """The examples checked by the pipeline with their pictures, as ``--html`` gets them."""
    pages = []
    for p in EXAMPLES:
        opts = CheckOptions(all_pairs=p.name == all_pairs_for, verify=p.name == "clean.txt", picture=True)
        r = check_file(p, opts)
        assert r.report is not None and r.picture, r.error
        pages.append(LevelPage(r.path, r.report, r.picture, r.error, r.warnings))
    pages.insert(2, LevelPage("examples/broken.txt", error=ERROR))
    return pages


@pytest.fixture(scope="module")
def pages() -> list[LevelPage]:
    return _pages()


@pytest.fixture(scope="module")
def site(tmp_path_factory, pages) -> Path:
    out = tmp_path_factory.mktemp("html") / "report"
    index = write_site(pages, out, FAIL_ON)
    assert index == out / "index.html"
    return out


class _Refs(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.refs: list[tuple[str, str]] = []  # (tag, url)
        self.tags: list[str] = []
        self.rows = 0

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        a = dict(attrs)
        for key in ("href", "src"):
            if a.get(key):
                self.refs.append((tag, a[key]))
        if tag == "tr":
            self.rows += 1


def _parse(path: Path) -> _Refs:
    p = _Refs()
    p.feed(path.read_text(encoding="utf-8"))
    return p


def test_every_reference_resolves_inside_the_site(site, pages):
    html_files = sorted(site.rglob("*.html"))
    assert len(html_files) == len(pages) + 1  # the index and one page per level
    for page in html_files:
        refs = _parse(page)
        assert "script" not in refs.tags, page
        assert refs.refs, page
        for tag, url in refs.refs:
            assert not urlparse(url).scheme and not url.startswith("//"), (page, url)
            target = (page.parent / unquote(url.split("#")[0])).resolve()
            assert target.is_file(), (page, url)
            assert target.is_relative_to(site.resolve()), (page, url)
            if tag == "img":
                with Image.open(target) as im:
                    im.verify()


def test_index_has_one_row_per_level_in_order(site, pages):
    text = (site / "index.html").read_text(encoding="utf-8")
    positions = [text.index(f">{p.source}</a>") for p in pages]
    assert positions == sorted(positions)
    assert _parse(site / "index.html").rows == len(pages) + 1  # + the header row
    assert ERROR.replace("'", "&#x27;") in text
    n_fail = sum(1 for p in pages if p.report is not None and p.report.failing)
    assert f"{n_fail} failing, 1 not checked" in text
    thumbs = list((site / "img").glob("*.thumb.png"))
    assert len(thumbs) == len(pages) - 1  # the broken level has no picture
    for t in thumbs:
        with Image.open(t) as im:
            assert im.width <= 200 and im.height <= 100


def test_level_pages_carry_findings_with_their_numbers(site, pages):
    too_high = next(p for p in pages if p.source.endswith("too_high.txt"))
    page = next(site.glob("levels/*too_high.txt.html")).read_text(encoding="utf-8")
    assert too_high.report.findings
    for f in too_high.report.findings:
        assert f.rule.id in page and f"{f.cell[0]},{f.cell[1]}" in page
        assert f.message.replace("'", "&#x27;") in page
        if f.jump is not None:
            assert (f.jump.miss or f.jump.reason) in page
            assert f.jump.take_off and f"{f.jump.landing[0]},{f.jump.landing[1]}" in page
    detour = next(p for p in pages if p.source.endswith("detour.txt"))
    assert detour.report.reachable_pairs  # all-pairs mode asks for the pairs
    dpage = next(site.glob("levels/*detour.txt.html")).read_text(encoding="utf-8")
    assert f"Reachable ledge pairs ({len(detour.report.reachable_pairs)})" in dpage
    assert "Reachable ledge pairs" not in page  # spawn mode: not asked


def test_an_existing_folder_is_replaced_only_when_it_is_ours(tmp_path, pages):
    few = pages[:2]
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    with pytest.raises(SiteError, match="not empty and not a paastar report"):
        write_site(few, mine)
    assert sorted(os.listdir(mine)) == ["notes.txt"]

    out = tmp_path / "report"
    write_site(pages, out)
    assert (out / MARKER).is_file()
    write_site(few, out)  # a previous report is replaced, not merged
    assert len(list((out / "levels").glob("*.html"))) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine", "report"]  # no leftovers

    levels = tmp_path / "levels"
    levels.mkdir()
    lvl = levels / "a.txt"
    lvl.write_text("S.G\n###\n")
    (levels / MARKER).write_text("")  # even a folder that looks like a report
    with pytest.raises(SiteError, match="over the level"):
        write_site(few, levels, inputs=[lvl])


def test_a_failed_build_leaves_the_previous_report(tmp_path, pages):
    out = tmp_path / "report"
    write_site(pages[:2], out)
    before = sorted(str(p.relative_to(out)) for p in out.rglob("*"))
    bad = [pages[0], LevelPage("x.txt", pages[0].report, b"not a png")]
    with pytest.raises(UnidentifiedImageError):
        write_site(bad, out)
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*")) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


# A real browser -----------------------------------------------------------------------

CHROMIUM = find_chromium()
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None,
    reason="headless Chromium not installed (Debian: apt-get install chromium; .ci/run does it)",
)


def _not_blank(png: bytes) -> None:
    with Image.open(io.BytesIO(png)) as im:
        im = im.convert("RGB")
        colours = im.getcolors(maxcolors=1 << 16)
        assert colours is None or len(colours) > 20, "screenshot has almost no colours"
        bg = max(colours)[1] if colours else None
        if colours:
            other = sum(n for n, c in colours if c != bg)
            assert other > 0.02 * im.width * im.height, "screenshot is almost all background"


@pytest.fixture(scope="module")
def browser():
    with Browser(CHROMIUM) as b:  # type: ignore[arg-type]
        yield b


@needs_chromium
def test_the_browser_helper_sees_broken_pages(tmp_path, browser):
    # The checks below can fail: a missing image and a console error are seen.
    page = tmp_path / "broken.html"
    page.write_text(
        '<!DOCTYPE html><html><body><img src="missing.png">'
        "<script>console.error('boom')</script></body></html>"
    )
    load = browser.load(page.as_uri())
    assert any("missing.png" in u for u, _ in load.failed)
    assert any("boom" in t for lvl, t in load.console if lvl == "error")


@needs_chromium
def test_the_site_in_headless_chromium(site, pages, browser, tmp_path):
    index = browser.load((site / "index.html").as_uri())
    shots = {"index": index.screenshot}
    seen, todo = set(), [index]
    while todo:
        load = todo.pop()
        assert not load.errors, (load.url, load.errors)
        assert all(u.startswith("file://") for u in load.requests), load.requests
        assert all(i["complete"] and i["naturalWidth"] > 0 for i in load.images), load.url
        pictured = "broken" not in load.url  # the level that failed to load has no picture
        assert bool(load.images) == pictured, load.url
        for href in load.links:
            url = href.split("#")[0]
            assert url.startswith("file://"), href
            if url not in seen and url != load.url:
                seen.add(url)
                todo.append(browser.load(url))
    level_urls = {u for u in seen if "/levels/" in u}
    assert len(level_urls) == len(pages)  # every level page is reachable from the index
    shots["level"] = browser.load(next(site.glob("levels/*too_high.txt.html")).as_uri()).screenshot
    for name, png in shots.items():
        _not_blank(png)
        (tmp_path / f"{name}.png").write_bytes(png)  # for a person to look at


@needs_chromium
def test_findings_read_the_same_without_javascript(site, pages, browser):
    page = next(p for p in pages if p.source.endswith("unreachable_platform.txt"))
    load = browser.load(next(site.glob("levels/*unreachable_platform.txt.html")).as_uri(), javascript=False)
    assert not load.errors
    for f in page.report.findings:
        assert f.message in load.text


# Through the CLI ----------------------------------------------------------------------


def test_check_html_writes_the_site_and_keeps_the_exit_code(tmp_path, cli):
    from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL

    out = tmp_path / "report"
    bad = tmp_path / "bad.txt"
    bad.write_text("S.Q\n###\n")
    files = [str(EXAMPLES[0]), str(bad), *(str(p) for p in EXAMPLES[1:])]
    r = cli("check", *files, "--html", out, "--format", "json")
    assert r.exit_code == EXIT_ERROR, r.output  # the bad file, as without --html
    index = (out / "index.html").read_text(encoding="utf-8")
    for f in files:
        assert f"{f}</a>" in index
    assert len(list((out / "levels").glob("*.html"))) == len(files)
    assert "unknown character" in next(out.glob("levels/002-bad.txt.html")).read_text()
    assert len(list((out / "img").glob("*.thumb.png"))) == len(files) - 1
    r2 = cli("check", *files[2:], "--html", out)
    assert r2.exit_code == EXIT_FAIL, r2.output  # findings fail the run; the site is replaced
    assert len(list((out / "levels").glob("*.html"))) == len(files) - 2
    # Refused before any work: a folder of the user's.
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "keep.txt").write_text("x")
    r3 = cli("check", *files[2:], "--html", mine)
    assert r3.exit_code == EXIT_ERROR and "not a paastar report" in r3.stderr
    assert os.listdir(mine) == ["keep.txt"]


def test_reachable_pairs_are_all_listed(site, pages):
    detour = next(p for p in pages if p.source.endswith("detour.txt"))
    text = next(site.glob("levels/*detour.txt.html")).read_text(encoding="utf-8")
    table = text[text.index('id="pairs"') :]
    table = table[: table.index("</table>")]
    rows = table.split("<tr>")[2:]  # after the header row
    groups: list[list[str]] = []
    succ: dict[int, list[int]] = {}
    for row in rows:
        cells = [c.split("</td>")[0].split(">", 1)[1] for c in row.split("<td")[1:]]
        assert int(cells[0]) == len(groups)
        groups.append(cells[1].split())
        succ[len(groups) - 1] = [int(j) for j in cells[2].split() if j != "-"]
    listed = []  # the pairs the groups and their edges stand for (closed transitively)
    for g, members in enumerate(groups):
        seen, todo = set(), [g]
        while todo:
            for j in succ[todo.pop()]:
                if j not in seen:
                    seen.add(j)
                    todo.append(j)
        targets = [c for j in seen for c in groups[j]] + members
        listed += [(a, b) for a in members for b in targets if a != b]
    expected = [(f"{a[0]},{a[1]}", f"{b[0]},{b[1]}") for a, b in detour.report.reachable_pairs]
    assert sorted(listed) == sorted(expected)


def test_verify_replays_are_on_the_level_page(site, pages):
    clean = next(p for p in pages if p.source.endswith("clean.txt"))
    v = clean.report.verify.to_json()
    assert v["paths"] >= 2
    text = next(site.glob("levels/*clean.txt.html")).read_text(encoding="utf-8")
    assert f"{v['paths']} path(s) replayed in the simulator: {v['executed']} executed" in text
