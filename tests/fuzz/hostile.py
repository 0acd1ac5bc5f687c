"""Hostile inputs for the CLI fuzz suite (issue 17): generated levels in every format the
loaders read (text, PNG, Tiled .tmx/.tmj), configurations (``paastar.toml``,
``pyproject.toml``) and command-line flags, and a runner that drives the real console script
as a subprocess under a memory limit and a timeout and classifies what came back.

Used by ``tests/fuzz/test_fuzz_cli.py`` (a short seeded run in the normal test run) and by
``benchmarks/fuzz.py`` (long runs). A *case* is one input file (with its own folder, so it may
have its own configuration); a *batch* is one ``paastar`` invocation on several cases with one
set of flags — starting Python and importing numpy costs about a second, and ``check`` must
keep checking the other files when one is bad anyway.

What passes: exit code 0, 1 or 2; stderr only ``error: ...`` / ``warning: ...`` lines; no
traceback; under ``check --format json`` one record per input, in order; and no input file
changed. Anything else is a *crash*, by kind: ``internal error: <type>`` (exit 3),
``traceback``, ``signal N``, ``timeout``, ``bad output``, ``input modified``.
"""

from __future__ import annotations

import base64
import hashlib
import io
import json
import os
import random
import re
import resource
import struct
import subprocess
import sys
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_TMJ = ROOT / "examples" / "tiled" / "level.tmj"
EXAMPLE_TMX = ROOT / "examples" / "tiled" / "level.tmx"
EXAMPLE_TSX = ROOT / "examples" / "tiled" / "tiles.tsx"

MEMORY_LIMIT = 2 * 1024**3  # bytes of address space for each paastar process (the 2 GB)
TIMEOUT = 120.0  # seconds for one batch

# Hostile numbers, as the command line and the configuration may spell them.
NUMBERS = [
    "0", "-0", "-1", "1e-320", "5e-324", "1e-9", "1e9", "1e20", "1e200", "1e308", "1.8e308",
    "inf", "-inf", "nan", "NaN", "1", "2", "3.5", "4", "8", "9", "16", "1000000", "0x10", "",
    " ", "abc", "1,5", "1_000", "٣", "\u00a0",
]
TOML_VALUES = [
    "0", "-1", "1e-320", "5e-324", "1e9", "1e20", "1e200", "1.7e308", "inf", "-inf", "nan",
    "true", '"4"', '""', "[]", "{}", '"1x1"', '"0x0"', '"99999x1"', '"floor"', '"pit"',
    '"nowhere"', "[1, 2]", '["#"]', '"#"', '"none"', '"leftmost"', '"#00ff00"', '"#zzzzzz"',
    "1979-05-27", "{a = 1}", '"\\u0000"', "3.5", "4", "2", "8", "9",
]
TOML_KEYS = [
    "jump_height", "jump-height", "jump_distance", "gravity", "run_speed", "jump_speed",
    "agent", "factor", "bottom", "tile_size", "preset", "unknown_key",
]
FLAGS = [
    "--jump-height", "--jump-distance", "--gravity", "--run-speed", "--jump-speed", "--factor",
    "--agent", "--bottom", "--tile-size", "--margin", "--max-states", "--trajectory", "--engine",
    "--fail-on", "--spawn", "--goal", "--legend", "--profile",
]
FLAG_VALUES = {
    "--agent": ["1x1", "2x2", "0x1", "1x0", "-1x1", "9999x9999", "1x", "x", "1.5x1", "abc"],
    "--bottom": ["floor", "pit", "lava", ""],
    "--trajectory": ["exact", "paper", "wobbly"],
    "--engine": ["fast", "pairwise", "slow"],
    "--fail-on": ["goal", "softlock", "unreachable", "none", "goal,softlock", "everything", ""],
    "--spawn": ["0,0", "1,0", "-1,0", "99999,0", "a,b", "1", "1,2,3", ""],
    "--goal": ["0,0", "5,0", "-1,-1", "1e9,0", ""],
    "--legend": ["default", "vglc-smb", "no-such-legend"],
    "--profile": ["swim", "no-such-profile", "smb-small-mario"],
}
TEXT_CHARS = "#.SG=^X- \t" + "Q@\x00\x7f\u00e9\u4e2d\ufeff\r"


# --- inputs ---------------------------------------------------------------------------------


@dataclass
class Case:
    """One input: files to write in its own folder (``files[0]`` is the level), and what
    generated it."""

    kind: str
    files: dict[str, bytes]
    level: str

    def write(self, folder: Path) -> Path:
        folder.mkdir(parents=True, exist_ok=True)
        for name, data in self.files.items():
            p = folder / name
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_bytes(data)
        return folder / self.level


def text_level(rng: random.Random, big: bool = False) -> Case:
    """Random grids of legend and junk characters, ragged rows, odd line ends, markers."""
    w = rng.choice([1, 2, 3, 6, 12, 30, 64]) if not big else rng.choice([400, 1000, 2000, 5000])
    h = rng.choice([1, 2, 3, 6, 12, 25]) if not big else rng.choice([1, 200, 400, 2000])
    style = rng.random()
    rows = []
    for y in range(h):
        if style < 0.5:  # a plausible level: solids below, air above
            row = "".join("#" if y >= h - 1 or rng.random() < 0.15 else "." for _ in range(w))
        else:
            row = "".join(rng.choice(TEXT_CHARS) for _ in range(w if rng.random() < 0.8 else rng.randint(0, w + 3)))
        rows.append(row)
    grid = [list(r) for r in rows]
    for mark in "SG":
        for _ in range(rng.choice([0, 1, 1, 1, 2])):
            if grid and grid[0]:
                y = rng.randrange(len(grid))
                if grid[y]:
                    grid[y][rng.randrange(len(grid[y]))] = mark
    sep = rng.choice(["\n", "\n", "\r\n", "\r"])
    text = sep.join("".join(r) for r in grid) + rng.choice(["", sep, sep * 3])
    data = text.encode("utf-8", errors="surrogatepass")
    if rng.random() < 0.05:
        data = bytes(rng.randrange(256) for _ in range(rng.randint(0, 200)))  # binary junk
    if rng.random() < 0.03:
        data = b""
    return Case("text-big" if big else "text", {"lvl.txt": data}, "lvl.txt")


def _png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png_level(rng: random.Random) -> Case:
    """Valid PNGs in odd modes and sizes, truncated ones, header bombs, random bytes."""
    from PIL import Image

    r = rng.random()
    if r < 0.55:
        mode = rng.choice(["RGB", "RGBA", "L", "LA", "P", "1", "I;16"])
        w, h = rng.choice([(1, 1), (6, 4), (12, 8), (30, 12), (1, 64), (64, 1), (48, 32)])
        img = Image.new("RGB", (w, h), (255, 255, 255))
        px = img.load()
        for y in range(h):
            for x in range(w):
                if y == h - 1 or rng.random() < 0.2:
                    px[x, y] = (0, 0, 0)
                elif rng.random() < 0.05:
                    px[x, y] = rng.choice([(0, 255, 0), (255, 0, 0), (rng.randrange(256), 128, 7)])
        out = io.BytesIO()
        img.convert(mode).save(out, "PNG")
        data = out.getvalue()
        if rng.random() < 0.15:
            data = data[: rng.randint(8, len(data))]  # truncated
    elif r < 0.8:  # a header that declares a huge (or zero) image with almost no data
        w = rng.choice([0, 1, 16_000_000, 100_000, 2**31 - 1, 65_535])
        h = rng.choice([0, 1, 100_000, 2**31 - 1, 65_535])
        ihdr = struct.pack(">IIBBBBB", w, h, 8, rng.choice([0, 2, 6, 3]), 0, 0, 0)
        idat = zlib.compress(b"\0" * rng.choice([0, 10, 1000]))
        data = b"\x89PNG\r\n\x1a\n" + _png_chunk(b"IHDR", ihdr) + _png_chunk(b"IDAT", idat) + _png_chunk(b"IEND", b"")
    else:
        data = b"\x89PNG\r\n\x1a\n" + bytes(rng.randrange(256) for _ in range(rng.randint(0, 300)))
    return Case("png", {"lvl.png": data}, "lvl.png")


def _mutate_json(rng: random.Random, node, depth: int = 0):
    """Replace a few values anywhere in a JSON tree with hostile ones."""
    hostile = [None, "", "12", "x" * 50, [], {}, [1], {"a": 1}, True, -1, 0, 1.5, 1e308, -1e308,
               2**31, 2**64, float("inf")]
    if isinstance(node, dict):
        out = {}
        for k, v in node.items():
            if rng.random() < 0.04:
                continue  # drop a key
            out[k] = rng.choice(hostile) if rng.random() < 0.05 else _mutate_json(rng, v, depth + 1)
        return out
    if isinstance(node, list):
        if len(node) > 50:  # tile data: flip a few GIDs
            node = list(node)
            for _ in range(rng.randint(0, 3)):
                node[rng.randrange(len(node))] = rng.choice([0, 1, 3, 99, -1, 2**32 + 1, 0x80000001, "a", None])
            return node
        return [rng.choice(hostile) if rng.random() < 0.05 else _mutate_json(rng, v, depth + 1) for v in node]
    return node


def _bomb(rng: random.Random) -> str:
    return base64.b64encode(zlib.compress(b"\0" * rng.choice([1441, 10**6, 4 * 10**7]), 9)).decode()


def tiled_level(rng: random.Random) -> Case:
    """The shipped example with hostile values, references and encodings."""
    tsx = EXAMPLE_TSX.read_bytes()
    files: dict[str, bytes] = {"tiles.tsx": tsx}
    if rng.random() < 0.5:
        doc = json.loads(EXAMPLE_TMJ.read_text())
        doc = _mutate_json(rng, doc)
        r = rng.random()
        layers = doc.get("layers") if isinstance(doc, dict) else None
        if r < 0.2 and isinstance(layers, list) and layers and isinstance(layers[0], dict):
            layers[0].update(data=_bomb(rng) if rng.random() < 0.7 else "!!notbase64", encoding="base64",
                             compression=rng.choice(["zlib", "gzip", "zstd", "lzma", ""]))
        elif r < 0.35 and isinstance(doc, dict) and isinstance(doc.get("tilesets"), list) and doc["tilesets"]:
            ref = rng.choice(["/proc/self/environ", "/dev/zero", "/dev/null", "missing.tsx", "../../etc/passwd",
                              "tiles.tsx", ".", "sub/loop.tsx"])
            if isinstance(doc["tilesets"][0], dict):
                doc["tilesets"][0]["source"] = ref
        elif r < 0.45 and isinstance(layers, list) and len(layers) > 2 and isinstance(layers[2], dict):
            objs = layers[2].get("objects")
            if isinstance(objs, list) and objs and isinstance(objs[0], dict):
                objs[0]["template"] = rng.choice(["/proc/self/environ", "t.tx", "missing.tj", "/dev/zero"])
                files["t.tx"] = b'<?xml version="1.0"?><template><object name="spawn" x="1" y="2"/></template>'
        if rng.random() < 0.05:
            text = "[" * rng.choice([100, 1000, 100_000]) + "]" * 3  # deep nesting
        else:
            text = json.dumps(doc)
        files["map.tmj"] = text.encode()
        return Case("tiled-json", files, "map.tmj")
    text = EXAMPLE_TMX.read_text()

    def attr(m: re.Match) -> str:
        if rng.random() < 0.08:
            return f'{m.group(1)}="{rng.choice(["", "-1", "abc", "1e999", "0", "99999999", "1.5", "&amp;"])}"'
        return m.group(0)

    text = re.sub(r'(\w+)="([^"]*)"', attr, text)
    r = rng.random()
    if r < 0.15:
        text = text.replace('<data encoding="csv">', f'<data encoding="base64" compression="zlib">{_bomb(rng)}<!--', 1)
        text = text.replace("</data>", "--></data>", 1)
    elif r < 0.25:
        text = text.replace('source="tiles.tsx"', f'source="{rng.choice(["/proc/self/environ", "/dev/zero", "nope.tsx"])}"')
    elif r < 0.3:
        text = '<?xml version="1.0"?><!DOCTYPE m [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">]><map>&c;</map>'
    elif r < 0.35:
        text = text[: rng.randint(0, len(text))]
    files["map.tmx"] = text.encode()
    return Case("tiled-xml", files, "map.tmx")


def _toml_table(rng: random.Random, prefix: str) -> str:
    lines = []
    for _ in range(rng.randint(1, 4)):
        lines.append(f"{rng.choice(TOML_KEYS)} = {rng.choice(TOML_VALUES)}")
    return f"[{prefix}]\n" + "\n".join(lines) + "\n"


def config_text(rng: random.Random) -> str:
    """A paastar.toml body: hostile physics, profiles, legends, overrides, deep nesting."""
    r = rng.random()
    if r < 0.08:
        depth = rng.choice([50, 500, 5000])
        return "a = " + "[" * depth + "]" * depth + "\n"
    if r < 0.12:
        depth = rng.choice([500, 5000])
        return "[physics]\njump_height = " + "{a = " * depth + "1" + "}" * depth + "\n"
    if r < 0.15:
        return "".join(chr(rng.randrange(1, 0x2FF)) for _ in range(rng.randint(0, 200)))
    parts = [_toml_table(rng, "physics")]
    if rng.random() < 0.3:
        parts.append("profile = " + rng.choice(['"swim"', '"nope"', "1", "[]"]) + "\n")
        parts.append(_toml_table(rng, "profiles.swim"))
    if rng.random() < 0.3:
        parts.append("[legend]\n" + "\n".join(
            f"{k} = {rng.choice(TOML_VALUES)}" for k in rng.sample(["solid", "empty", "spawn", "goal", "one_way", "hazard", "preset"], 2)) + "\n")
    if rng.random() < 0.2:
        files = rng.choice(['"*.txt"', '"**"', '["a", 1]', '"["', "1"])
        parts.append(f"[[overrides]]\nfiles = {files}\njump_height = {rng.choice(TOML_VALUES)}\n")
    if rng.random() < 0.15:
        parts.append("fail-on = " + rng.choice(['"goal"', '["x"]', "1", '"none"']) + "\n")
    # the top-level keys must come before the tables
    parts.sort(key=lambda p: p.startswith("["))
    return "".join(parts)


def with_config(rng: random.Random, case: Case) -> Case:
    body = config_text(rng)
    if rng.random() < 0.3:
        body = "[tool.paastar]\n" + re.sub(r"^\[", "[tool.paastar.", body, flags=re.M) if not body.startswith("a =") else body
        case.files["pyproject.toml"] = body.encode("utf-8", errors="surrogatepass")
    else:
        case.files["paastar.toml"] = body.encode("utf-8", errors="surrogatepass")
    case.kind += "+config"
    return case


def gen_case(rng: random.Random, big: bool = False) -> Case:
    r = rng.random()
    if big and r < 0.3:
        case = text_level(rng, big=True)
    elif r < 0.4:
        case = text_level(rng)
    elif r < 0.6:
        case = png_level(rng)
    else:
        case = tiled_level(rng)
    if rng.random() < 0.3:
        case = with_config(rng, case)
    return case


_ACCEPTED: dict[str, set[str]] = {}


def accepted(command: str) -> set[str]:
    """The options ``paastar COMMAND`` takes (so flags are hostile values, not unknown names)."""
    if command not in _ACCEPTED:
        import typer.main

        from paastar_cli.cli import app

        group = typer.main.get_command(app)
        # The group builds its commands lazily (start-up time): ask it, not its .commands.
        cmd = group.get_command(None, command)  # type: ignore[attr-defined]
        _ACCEPTED[command] = {o for p in cmd.params for o in getattr(p, "opts", [])}
    return _ACCEPTED[command]


def gen_flags(rng: random.Random, allowed: set[str] | None = None) -> list[str]:
    """Mostly none; else one to three hostile flags (among ``allowed``)."""
    if rng.random() < 0.55:
        return []
    names = [f for f in FLAGS if allowed is None or f in allowed]
    out: list[str] = []
    for flag in rng.sample(names, min(len(names), rng.randint(1, 3))):
        values = FLAG_VALUES.get(flag, NUMBERS)
        out += [flag, rng.choice(values)]
    return out


# --- running --------------------------------------------------------------------------------


def _limit_memory() -> None:  # preexec_fn: runs in the child before exec
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def _digest(paths: list[Path]) -> dict[str, str]:
    out = {}
    for folder in {p.parent for p in paths}:
        for f in sorted(folder.rglob("*")):
            if f.is_file() and not f.is_symlink():
                out[str(f)] = hashlib.sha256(f.read_bytes()).hexdigest()
    return out


@dataclass
class Outcome:
    command: list[str]
    cases: list[Case]
    paths: list[Path]
    returncode: int | None
    seconds: float
    crashes: list[tuple[str, str]] = field(default_factory=list)  # (kind, detail)
    stderr: str = ""
    stdout: str = ""


ALLOWED_LINE = re.compile(r"^(error|warning): ")


def run_batch(command: str, cases: list[Case], flags: list[str], folder: Path, timeout: float = TIMEOUT) -> Outcome:
    """Write the cases under ``folder`` and run ``paastar COMMAND`` on them."""
    paths = [case.write(folder / f"case{i}") for i, case in enumerate(cases)]
    argv = [sys.executable, "-m", "paastar_cli", command, *map(str, paths), *flags]
    if command == "check":
        argv += ["--format", "json", "--no-timings"] if _has_no_timings() else ["--format", "json"]
    before = _digest(paths)
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "COLUMNS": "200",
           "NO_COLOR": "1", "PYTHONPATH": str(ROOT)}
    start = time.perf_counter()
    try:
        r = subprocess.run(argv, capture_output=True, timeout=timeout, preexec_fn=_limit_memory,
                           cwd=folder, env=env, stdin=subprocess.DEVNULL)
        rc, out, err = r.returncode, r.stdout.decode("utf-8", "replace"), r.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired as exc:
        rc, out, err = None, (exc.stdout or b"").decode("utf-8", "replace"), (exc.stderr or b"").decode("utf-8", "replace")
    o = Outcome(argv[3:], cases, paths, rc, time.perf_counter() - start, stderr=err, stdout=out)
    o.crashes = classify(command, paths, rc, out, err)
    if _digest(paths) != before:
        o.crashes.append(("input modified", ""))
    return o


_NO_TIMINGS: bool | None = None


def _has_no_timings() -> bool:
    global _NO_TIMINGS
    if _NO_TIMINGS is None:
        from paastar_cli.commands import check

        _NO_TIMINGS = "no_timings" in check.check.__code__.co_varnames
    return _NO_TIMINGS


def classify(command: str, paths: list[Path], rc: int | None, out: str, err: str) -> list[tuple[str, str]]:
    crashes: list[tuple[str, str]] = []
    if rc is None:
        return [("timeout", "")]
    if rc < 0:
        return [(f"signal {-rc}", "")]
    for line in err.splitlines():
        m = re.match(r"internal error: (\w+) at (\S+):", line)
        if m:
            crashes.append((f"internal error: {m.group(1)}", m.group(2)))
    if "Traceback (most recent call last)" in out + err:
        last = [ln for ln in err.splitlines() if ln.strip()][-1:] or [""]
        crashes.append(("traceback", last[0][:160]))
    if rc not in (0, 1, 2) and not crashes:
        crashes.append((f"exit {rc}", ""))
    if crashes:
        return crashes
    bad = [ln for ln in err.splitlines() if ln.strip() and not ALLOWED_LINE.match(ln)]
    if bad:
        crashes.append(("bad output", bad[0][:160]))
    if command == "check" and rc in (0, 1, 2) and out.strip():
        try:
            doc = json.loads(out)
            got = [f["path"] for f in doc["files"]]
        except (ValueError, KeyError, TypeError):
            crashes.append(("bad output", "check --format json is not a report"))
        else:
            if got != [str(p) for p in paths]:
                crashes.append(("bad output", f"{len(got)} records for {len(paths)} files"))
    elif command == "check" and rc in (0, 1) :
        crashes.append(("bad output", "no JSON report"))
    return crashes


def plan(seed: int, cases: int, batch: int = 12, big: bool = False) -> list[tuple[str, list[Case], list[str]]]:
    """The batches of a seeded run: ``(command, cases, flags)``; the same seed gives the same
    inputs. Most batches are ``check`` (several files, one flag set); some are ``path``,
    ``config`` or ``diff`` on one or two files."""
    rng = random.Random(seed)
    out: list[tuple[str, list[Case], list[str]]] = []
    done = 0
    while done < cases:
        # every command early on (a short run covers all four), then mostly check
        r = [0.85, 0.92, 0.97][len(out)] if len(out) < 3 else rng.random()
        if r < 0.8:
            command, k = "check", min(batch, cases - done)
        elif r < 0.9:
            command, k = "path", 1
        elif r < 0.95:
            command, k = "config", 1
        else:
            command, k = "diff", min(2, cases - done)
        if command == "diff" and k < 2:
            command = "path"
        chunk = [gen_case(rng, big) for _ in range(k)]
        out.append((command, chunk, gen_flags(rng, accepted(command))))
        done += k
    return out


def campaign(
    seed: int,
    cases: int,
    folder: Path,
    batch: int = 12,
    big: bool = False,
    budget: float | None = None,
    workers: int = 2,
    report: Callable[[Outcome], None] | None = None,
) -> list[Outcome]:
    """Run a seeded plan (see :func:`plan`), ``workers`` paastar processes at a time; batches
    not started when ``budget`` seconds have passed are skipped."""
    from concurrent.futures import ThreadPoolExecutor

    batches = plan(seed, cases, batch, big)
    start = time.perf_counter()

    def one(i: int) -> Outcome | None:
        if budget is not None and time.perf_counter() - start > budget:
            return None
        command, chunk, flags = batches[i]
        o = run_batch(command, chunk, flags, folder / f"b{i}")
        if report is not None:
            report(o)
        return o

    with ThreadPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(one, range(len(batches))))
    return [o for o in results if o is not None]
