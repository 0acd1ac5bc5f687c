"""False positives and false negatives of PAA*, against a ground truth that is not PAA*.

For every level of the suite and every ordered pair of distinct ledges (the paper's
protocol; ledges from ``find_platforms``), three verdicts:

* PAA* with the paper's trajectory approximation (``--trajectory paper``), fast engine;
* PAA* with the exact swept arc (``--trajectory exact``), fast engine;
* the ground truth of :mod:`paastar_cli.sim.groundtruth` — exhaustive search of the
  fixed-step game the simulator plays — in two readings, ``strict`` (the model's aligned
  positions: no take-off or landing overhanging an edge) and ``lenient`` (plain physics:
  any overlap supports the box).

FP: PAA* says reachable, the truth says not. FN: the reverse. FP rate = FP / truly
unreachable pairs, FN rate = FN / truly reachable pairs.

*Borderline* pairs are set apart. A disagreement is kept as an FP or FN only when the truth
is the same for a profile ``--epsilon`` cells weaker and ``--epsilon`` cells stronger in both
jump height and jump distance; otherwise the pair sits on a limit of the profile (a jump
that needs exactly H or exactly D: whether it flies depends on the simulator's step, not on
the level) and counts as borderline.

Every FP (strict reading) is listed with its level and pair, its cause (the first jump on
the PAA* path that the exact sweep cannot land, classified) and the outcome of replaying
the PAA* path in the simulator (:mod:`paastar_cli.sim.controller`). A sample of true
positives (``--replay-sample`` per level and mode) is replayed too.

The suite: ``--levels`` generated levels (``generate(w, h, seed)`` with seeds ``--seed0`` ..,
w in 12..24, h in 8..12 drawn from the seed), profiles, agents and bottom edges cycling over
the lists below; plus ``examples/*.txt`` with the default profile (H = 4, D = 6), 1x1,
floor. Factor 1.

    python benchmarks/fpfn.py                      # the published table, ~3 min on 2 cores
    python benchmarks/fpfn.py --levels 40 --jobs 1 --list
    python benchmarks/fpfn.py --json fpfn.json
    python benchmarks/fpfn.py --moves --levels 40   # issue 11's moves, one row each

``--moves``: one suite run per move of issue 11, each on the generated levels changed to
use it (``MOVES``: ladders planted on floors, springs in floors, one-way platforms to drop
through, the map wrapped sideways; air jumps and wall kicks on the plain levels), with the move on in PAA* (``make_problem``), in the
simulator and in the ground truth; the base physics is ``--mechanic``'s.
"""

from __future__ import annotations

import argparse
import itertools
import json
import multiprocessing
import random
import sys
import time
import zlib
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import EXAMPLES, machine_info

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels import load_level
from paastar_cli.levels.generate import generate
from paastar_cli.levels.model import Level, Tile
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search import jumpgraph
from paastar_cli.search.chains import EXACT as EXACT_CHAINSET
from paastar_cli.search.chains import exact_chain_ids
from paastar_cli.search.filters import PAPER
from paastar_cli.search.filters.jump_trajectory_exact import tables
from paastar_cli.search.moves import Moves, make_problem
from paastar_cli.search.problem import Problem
from paastar_cli.search.state import FALLING, GROUNDED, JUMPING
from paastar_cli.sim.controller import Air, plan, verify_path
from paastar_cli.sim.groundtruth import GroundTruth, GTLadder, ledge_cells
from paastar_cli.sim.launch import launches_of
from paastar_cli.sim.simulator import DEFAULT_DT, sim_moves_of
from paastar_cli.sim.world import subdivide

PROFILES = [(4.0, 6.0), (3.5, 6.5), (2.0, 6.0), (5.0, 5.0), (4.5, 8.5)]  # (H, D) cells
AGENTS = [(1, 1), (1, 1), (1, 2), (2, 1)]
MODES = ("paper", "exact")
# issue 10's mechanics, each applied to every profile of the suite (--mechanic NAME, or
# --mechanics for the per-mechanic table). Values: PhysicsProfile changes (speeds in cells/s
# of the profile's own jump height: "hop" is a 1-cell lowest jump) and the top edge.
MECHANICS = {
    "none": ({}, "solid"),
    "variable-jump": ({"jump_height_min": 1.0}, "solid"),
    "air-full": ({"air_control": "full"}, "solid"),
    "air-none": ({"air_control": "none"}, "solid"),
    "max-fall-speed": ({"max_fall_speed": 12.0}, "solid"),
    "top-open": ({}, "open"),
    "default": ({"jump_height_min": 1.0}, "open"),  # the command line's default profile
}


def with_mechanic(phys: PhysicsProfile, mechanic: str) -> PhysicsProfile:
    changes = dict(MECHANICS[mechanic][0])
    hmin = changes.pop("jump_height_min", None)
    if hmin is not None:
        changes["jump_speed_min"] = min((2 * phys.gravity * hmin) ** 0.5, phys.jump_speed)
    return phys.with_mechanics(**changes) if changes else phys
READINGS = ("strict", "lenient")


def plant_ladders(level, seed: int):
    """1-3 ladders, each 2-6 cells up a column from a floor top (through empty cells)."""
    rng = random.Random(seed * 7919 + 2)
    t = level.tiles.copy()
    h, w = t.shape
    for _ in range(rng.randint(1, 3)):
        tops = [(x, y) for y in range(1, h) for x in range(w) if t[y, x] == Tile.SOLID and t[y - 1, x] == Tile.EMPTY]
        if not tops:
            break
        x, y = rng.choice(tops)
        y -= 1
        for _ in range(rng.randint(2, 6)):
            if y < 0 or t[y, x] != Tile.EMPTY:
                break
            t[y, x] = Tile.LADDER
            y -= 1
    return Level(tiles=t, source=level.source + " +ladders")


def plant_springs(level, seed: int):
    """1-2 floor tops turned into springs."""
    rng = random.Random(seed * 7919 + 3)
    t = level.tiles.copy()
    h, w = t.shape
    tops = [(x, y) for y in range(1, h) for x in range(w) if t[y, x] == Tile.SOLID and t[y - 1, x] == Tile.EMPTY]
    for x, y in rng.sample(tops, min(len(tops), rng.randint(1, 2))):
        t[y, x] = Tile.SPRING
    return Level(tiles=t, source=level.source + " +springs")


def one_ways(level, seed: int):
    """``sprinkle``'s one-way platforms without its hazards."""
    out = sprinkle(level, seed)
    t = out.tiles.copy()
    t[t == Tile.HAZARD] = Tile.EMPTY
    return Level(tiles=t, source=level.source + " +one-way")


# issue 11's moves (--moves): the level change that brings the move in, the search's moves
# (spring_height in units of the profile's jump height H) and the map's wrap.
MOVES = {
    "ladders": (plant_ladders, {}, "none"),
    "drop-through": (one_ways, {"drop_through": True}, "none"),
    "springs": (plant_springs, {"spring_height": 2.0}, "none"),
    "wrap": (None, {}, "horizontal"),
    "air-jumps": (None, {"air_jumps": 1}, "none"),  # a double jump at the jump's height
    "wall-jump": (None, {"wall_jump": True}, "none"),  # kicks off the levels' own walls
}


def moves_of(move: str | None, H: float) -> tuple[Moves, str]:
    """The search's :class:`Moves` and the wrap of ``move`` (None: no move) for a jump of H."""
    if move is None:
        return Moves(), "none"
    _, kw, wrap = MOVES[move]
    kw = dict(kw)
    if "spring_height" in kw:
        kw["spring_height"] = kw["spring_height"] * H
    return Moves(wrap=wrap, **kw), wrap


def suite(levels: int, seed0: int, tiles: bool = False):
    """(id, level, profile, agent, bottom) for the generated levels, then the examples.
    ``tiles``: sprinkle one-way platforms and hazards over the generated levels."""
    kind = "tiles" if tiles else "gen"
    for i in range(levels):
        seed = seed0 + i
        rng = random.Random(seed)
        w, h = rng.randint(12, 24), rng.randint(8, 12)
        H, D = PROFILES[i % len(PROFILES)]
        agent = AGENTS[(i // len(PROFILES)) % len(AGENTS)]
        bottom = "pit" if i % 3 == 0 else "floor"
        yield (f"{kind} {w}x{h} seed {seed}", (kind, w, h, seed), (H, D), agent, bottom)
    for path in sorted(EXAMPLES.glob("*.txt")):
        yield (f"examples/{path.name}", ("file", str(path)), (4.0, 6.0), (1, 1), "floor")


def load(spec, move: str | None = None):
    if spec[0] == "gen":
        level = generate(spec[1], spec[2], spec[3])
    elif spec[0] == "tiles":
        level = sprinkle(generate(spec[1], spec[2], spec[3]), spec[3])
    else:
        return load_level(spec[1])
    change = MOVES[move][0] if move is not None else None
    return change(level, spec[3]) if change is not None else level


def sprinkle(level, seed: int):
    """1-3 one-way platforms (2-4 cells) in empty rows, and up to 2 hazards on floors."""
    rng = random.Random(seed * 7919 + 1)
    t = level.tiles.copy()
    h, w = t.shape
    for _ in range(rng.randint(1, 3)):
        y, x = rng.randrange(1, h - 2), rng.randrange(w - 3)
        run = t[y, x : x + rng.randint(2, 4)]
        run[run == Tile.EMPTY] = Tile.ONE_WAY
    for _ in range(rng.randint(0, 2)):
        y, x = rng.randrange(1, h - 1), rng.randrange(w)
        if t[y, x] == Tile.EMPTY and t[y + 1, x] == Tile.SOLID:
            t[y, x] = Tile.HAZARD
    return Level(tiles=t, source=level.source + " +tiles")


def exact_chains():
    """The chains ``--trajectory exact`` runs (built from ``exact_chain_ids``)."""
    return EXACT_CHAINSET


def chain_warning() -> str | None:
    """A line to print when the registered exact chains are not ``exact_chain_ids()``."""
    want = exact_chain_ids()
    got = {
        m: tuple(f.id for f in chain)
        for m, chain in zip((GROUNDED, JUMPING, FALLING), exact_chains().chains, strict=False)
    }
    if got != {m: tuple(want[m]) for m in (GROUNDED, JUMPING, FALLING)}:
        return f"WARNING: the registered --trajectory exact chains {got} are not exact_chain_ids() {want}"
    return None


NO_JUMP_FAILS = "every jump on the path can be landed by the exact sweep"


def classify_fp(problem: Problem, result) -> str:
    """Why a PAA* path no character can fly fails: its first jump the exact sweep rejects."""
    t = tables(problem.ctx)
    p = problem.ctx.physics
    for item in plan(list(result.fine_path)):
        if not isinstance(item, Air):
            continue
        (gx, gy), (x, y) = item.take_off, item.landing
        v0y = -p.jump_speed if item.kind == "jump" else 0.0
        if t.lands(gx, gy, x, y, v0y, p.run_speed):
            continue
        if not item.waypoints:
            return "one-move air time (the grounded chain does not check the arc)"
        if item.kind == "jump" and abs((gy - y) - p.jump_height) < 1e-6:
            return "landing exactly H above the take-off (level with the ledge only at the apex)"
        return "sub-cell collision the approximated arc misses"
    return NO_JUMP_FAILS


def classify_fn(problem: Problem, reach: dict, gt: GroundTruth, pair) -> str:
    """Why PAA* misses a pair the strict truth reaches: the first air time on the truth's
    route (platform to platform) that PAA* has no edge for, and whether the exact sweep
    lands it (then only the model's 8-connected cell moves cannot follow the arc)."""
    from collections import deque

    a, b = pair
    pa, pb = gt.platform_of(a), gt.platform_of(b)
    prev = {pa.index: None}
    todo = deque([pa.index])
    while todo:
        q = todo.popleft()
        for r in gt.out_edges(gt.node(q), "strict"):
            if r not in prev:
                prev[r] = q
                todo.append(r)
    route = [pb.index]
    while prev[route[-1]] is not None:
        route.append(prev[route[-1]])
    route.reverse()
    t = tables(problem.ctx)
    p = problem.ctx.physics
    for u, v in itertools.pairwise(route):
        P, Q = gt.node(u), gt.node(v)
        if isinstance(P, GTLadder) or isinstance(Q, GTLadder):
            return "a climb, a let-go or a grab on the truth's route that PAA* does not make"
        src = [(x, P.y) for x in range(P.x0, P.x1 + 1)]
        dst = [(x, Q.y) for x in range(Q.x0, Q.x1 + 1)]
        if any(d in reach.get(s, ()) for s in src for d in dst):
            continue
        lands = any(
            t.lands(sx, sy, dx, dy, v0y, p.run_speed)
            for sx, sy in src
            for dx, dy in dst
            for v0y in (-p.jump_speed, 0.0)
        )
        what = f"{P.x0}..{P.x1},{P.y} -> {Q.x0}..{Q.x1},{Q.y}"
        if lands:
            return f"air time {what}: the exact sweep lands it; no cell path of the model's moves follows it"
        # A jump a hair lower or higher (1e-6 cells) lands it: its apex is exactly on a
        # one-way top, which the exact sweep counts as neither staying nor falling back.
        for dh in (-1e-6, 1e-6):
            v = -((p.jump_speed**2 + 2 * dh * p.gravity) ** 0.5)
            if any(t.lands(sx, sy, dx, dy, v, p.run_speed) for sx, sy in src for dx, dy in dst):
                return (
                    f"air time {what}: its apex is exactly on a one-way top (ambiguous; exact "
                    "mode counts neither outcome)"
                )
        return f"air time {what}: not landable aligned by the exact sweep (a simulator-only route)"
    return "every air time on the truth's route has a PAA* edge (multi-hop)"


def run_level(args):
    (name, spec, (H, D), agent, bottom, eps, sample, dt, factor, mechanic, *more) = args
    move = more[0] if more else None
    t0 = time.perf_counter()
    c0 = time.process_time()
    level = load(spec, move)
    top = MECHANICS[mechanic][1]
    phys = with_mechanic(PhysicsProfile.from_jump(H, D), mechanic)
    ledges = ledge_cells(level, agent, bottom)
    pairs = [(a, b) for a in ledges for b in ledges if a != b]
    if move is None:
        problems = {
            "paper": Problem(level, phys, agent=agent, bottom=bottom, factor=factor, chains=PAPER, top=top),
            "exact": Problem(
                level, phys, agent=agent, bottom=bottom, factor=factor, chains=exact_chains(), top=top
            ),
        }
    else:
        if factor != 1:
            raise SystemExit("--moves runs at factor 1")
        moves, wrap = moves_of(move, H)
        problems = {
            mode: make_problem(level, phys, agent, factor, bottom, chains=ch, top=top, moves=moves)
            for mode, ch in (("paper", PAPER), ("exact", exact_chains()))
        }
    sim_moves = sim_moves_of(problems["exact"])
    sim_launches = launches_of(problems["exact"])
    gt_wrap = "none" if move is None else moves_of(move, H)[1]
    said = {}
    timing = {}
    for mode, pr in problems.items():
        t = time.perf_counter()
        rep = check_level(pr, None, None, all_pairs=True, engine="fast", explain=False)
        said[mode] = {tuple(map(tuple, p)) for p in rep.reachable_pairs}
        timing[mode] = time.perf_counter() - t
    t = time.perf_counter()
    truths: dict = {}

    def truth(which: str, reading: str):
        key = (which, reading)
        if key not in truths:
            if which not in truths:
                prof = {
                    "nominal": phys,
                    "weak": with_mechanic(PhysicsProfile.from_jump(H - eps, D - eps), mechanic),
                    "strong": with_mechanic(PhysicsProfile.from_jump(H + eps, D + eps), mechanic),
                }[which]
                # At factor N the truth plays the same game measured in 1/N cells, so that
                # "aligned" means aligned with a fine cell, as PAA*'s positions are; with an
                # open top, on the level with the problem's sky rows (the same fine cells).
                n = factor
                grid = problems["paper"].grid_level
                fine_level = Level(tiles=subdivide(grid.tiles, n)) if n > 1 else grid
                truths[which] = GroundTruth(
                    fine_level,
                    prof.scaled(n) if n > 1 else prof,
                    agent=(agent[0] * n, agent[1] * n),
                    bottom=bottom,
                    dt=dt,
                    moves=sim_moves,
                    launches=sim_launches,
                    wrap=gt_wrap,
                )
            # the truth's cells: the level's own (with the sky rows of an open top), also on
            # a map that wraps (whose search cells are those of its middle copy)
            rows = problems["paper"].top_rows
            n = factor
            fine = {c: (c[0] * n, (c[1] + rows) * n + n - 1) for c in ledges}
            back = {v: k for k, v in fine.items()}
            got = truths[which].reachable_pairs(list(fine.values()), reading)
            truths[key] = {(back[a], back[b]) for a, b in got}
        return truths[key]

    asked = set(pairs)  # PAA*'s verdicts are counted on the ledge pairs asked (ladders add ledges)
    out = {
        "name": name,
        "profile": [H, D],
        "agent": list(agent),
        "bottom": bottom,
        "pairs": len(pairs),
        "rows": {},
        "fps": [],
        "fns": [],
        "replays": Counter(),
        "tp_failures": [],
    }
    for reading in READINGS:
        tr = truth("nominal", reading)
        for mode in MODES:
            got = said[mode]
            row = Counter(pairs=len(pairs), true=len(tr), said=len(got & asked))
            for pair in pairs:
                a, b = pair in got, pair in tr
                if a == b:
                    row["tp" if a else "tn"] += 1
                    continue
                weak, strong = pair in truth("weak", reading), pair in truth("strong", reading)
                if weak != strong or weak != b:
                    row["borderline"] += 1
                    row["borderline_true" if b else "borderline_false"] += 1
                    continue
                if a:
                    row["fp"] += 1
                    out["fps"].append((mode, reading, pair))
                else:
                    row["fn"] += 1
                    out["fns"].append((mode, reading, pair))
            out["rows"][(mode, reading)] = row
    timing["truth"] = time.perf_counter() - t
    # Replays: every strict FP path, and a sample of strict true positives per mode.
    t = time.perf_counter()
    fp_details = []
    for mode, reading, pair in out["fps"]:
        if reading != "strict":
            continue
        pr = problems[mode]
        res = pr.paastar(*pair)
        v = verify_path(pr, res, dt)
        cause = classify_fp(pr, res)
        fp_details.append(
            {
                "mode": mode,
                "pair": pair,
                "cause": cause,
                "executed": v.executed,
                "aligned": v.aligned,
                "divergence": None if v.divergence is None else v.divergence.reason,
            }
        )
        out["replays"][(mode, "fp", "executed" if v.executed else "failed")] += 1
        if v.executed and not v.aligned:
            out["replays"][(mode, "fp", "edge-only")] += 1
    out["fp_details"] = fp_details
    fn_details = []
    for mode, reading, pair in out["fns"]:
        if reading != "strict" or factor != 1:
            continue
        pr = problems[mode]
        graph = jumpgraph.build(pr)
        adj = graph.adjacency()
        w = pr.ctx.width
        rows = pr.top_rows

        def cell(node: int, pr=pr, w=w, rows=rows) -> tuple[int, int]:
            x, y = pr.to_coarse((node % w, node // w))  # the level's cell (folded on a wrap)
            return (x, y + rows)  # the truth's (sky rows included)

        reach = {cell(node): {cell(o) for o in outs} for node, outs in adj.items()}
        (x1, y1), (x2, y2) = pair  # the truth's cells have the sky rows of an open top
        in_truth = ((x1, y1 + rows), (x2, y2 + rows))
        fn_details.append(
            {"mode": mode, "pair": pair, "cause": classify_fn(pr, reach, truths["nominal"], in_truth)}
        )
    out["fn_details"] = fn_details
    rng = random.Random(zlib.crc32(name.encode()))
    strict_truth = truth("nominal", "strict")
    for mode in MODES:
        tps = sorted(p for p in said[mode] if p in strict_truth)
        rng.shuffle(tps)
        pr = problems[mode]
        for pair in tps[:sample]:
            res = pr.paastar(*pair)
            v = verify_path(pr, res, dt)
            out["replays"][(mode, "tp", "executed" if v.executed else "failed")] += 1
            if v.executed and v.aligned:
                out["replays"][(mode, "tp", "aligned")] += 1
            if not v.executed:
                cause = classify_fp(pr, res)
                kind = "tp-bad-path" if cause != NO_JUMP_FAILS else "tp-controller"
                out["replays"][(mode, kind)] += 1
                out["tp_failures"].append(
                    {"mode": mode, "pair": pair, "cause": cause, "divergence": v.divergence.reason}
                )
    timing["replay"] = time.perf_counter() - t
    timing["total"] = time.perf_counter() - t0
    timing["cpu"] = time.process_time() - c0
    out["timing"] = timing
    return out


def dt_study_level(args):
    """Ground-truth pairs of one level at each step size, both readings."""
    (name, spec, (H, D), agent, bottom, dts) = args
    level = load(spec)
    phys = PhysicsProfile.from_jump(H, D)
    ledges = ledge_cells(level, agent, bottom)
    out = {}
    for dt in dts:
        gt = GroundTruth(level, phys, agent=agent, bottom=bottom, dt=dt)
        for reading in READINGS:
            out[(dt, reading)] = gt.reachable_pairs(ledges, reading)
    return name, out


def dt_study(levels: int, seed0: int, jobs: int) -> None:
    """How many ground-truth verdicts change with the step, against the finest step."""
    dts = [1 / 60, 1 / 120, 1 / 240, 1 / 480, 1 / 960]
    items = [(n, s, p, a, b, dts) for n, s, p, a, b in suite(levels, seed0)]
    if jobs > 1:
        with multiprocessing.Pool(jobs) as pool:
            res = pool.map(dt_study_level, items, chunksize=2)
    else:
        res = [dt_study_level(it) for it in items]
    ref = dts[-1]
    print(
        f"ground truth at each dt against dt = 1/{round(1 / ref)} s, {len(res)} levels (seeds {seed0}.., and the examples):"
    )
    print(f"{'dt':>8} {'reading':<8} {'pairs reachable':>16} {'verdicts changed':>17}")
    for dt in dts:
        for reading in READINGS:
            tot = sum(len(o[(dt, reading)]) for _, o in res)
            changed = sum(len(o[(dt, reading)] ^ o[(ref, reading)]) for _, o in res)
            print(f"{'1/' + str(round(1 / dt)):>8} {reading:<8} {tot:>16} {changed:>17}")


def rate(num: int, den: int) -> str:
    return "-" if den == 0 else f"{100.0 * num / den:.2f}%"


def mechanics_table(a, argv, moves: bool = False) -> int:
    """One suite run per mechanic (``moves``: per move of issue 11, on ``--mechanic``); the
    strict reading's FP and FN of both modes, and the replays of the exact mode's sampled
    true positives. Every exact-mode strict FP and every failed replay is listed after."""
    info = machine_info()
    print(f"machine: {info['platform']}, {info['implementation']} {info['python']}, cpu_count={info['cpu_count']}")
    cmd = "python benchmarks/fpfn.py " + " ".join(argv if argv is not None else sys.argv[1:])
    print(f"command: {cmd.strip()}")
    header = f"{'move' if moves else 'mechanic':<15} {'pairs':>6} {'true':>6} {'exact':>6} {'FP':>4} {'FN':>5} {'FN rate':>8} {'paper FP':>8} {'replays':>9} {'s':>5} {'cpu s':>6}"
    print(header)
    print("-" * len(header))
    rows = [(m, a.mechanic, m) for m in MOVES if not a.only or m in a.only] if moves else [(m, m, None) for m in MECHANICS]
    notes = []
    bad = 0
    for label, mech, move in rows:
        t0 = time.perf_counter()
        items = [
            (name, spec, prof, agent, bottom, a.epsilon, a.replay_sample, a.dt, a.factor, mech, move)
            for name, spec, prof, agent, bottom in suite(a.levels, a.seed0, a.tiles)
            if not ((a.no_examples or moves) and spec[0] == "file")
        ]
        if a.jobs > 1:
            with multiprocessing.Pool(a.jobs) as pool:
                results = pool.map(run_level, items, chunksize=4)
        else:
            results = [run_level(it) for it in items]
        ex, pa, rep = Counter(), Counter(), Counter()
        for r in results:
            ex.update(r["rows"][("exact", "strict")])
            pa.update(r["rows"][("paper", "strict")])
            rep.update(r["replays"])
        flown = rep[("exact", "tp", "executed")]
        tried = flown + rep[("exact", "tp", "failed")]
        fn_den = ex["true"] - ex["borderline_true"]
        bad += ex["fp"] + rep[("exact", "tp", "failed")]
        for r in results:
            for d in r["fp_details"]:
                if d["mode"] == "exact":
                    notes.append(f"  {label}: FP {r['name']} {d['pair']}: {d['cause']}; replay {'executed' if d['executed'] else 'fails: ' + str(d['divergence'])}")
            for d in r["tp_failures"]:
                if d["mode"] == "exact":
                    notes.append(f"  {label}: replay of a true positive fails {r['name']} {d['pair']}: {d['divergence']}")
        causes = Counter(d["cause"] for r in results for d in r["fn_details"] if d["mode"] == "exact")
        for cause, k in causes.most_common():
            notes.append(f"  {label}: {k} strict FN(s): {cause}")
        cpu = sum(r["timing"].get("cpu", 0.0) for r in results)
        print(
            f"{label:<15} {ex['pairs']:>6} {ex['true']:>6} {ex['said']:>6} {ex['fp']:>4} {ex['fn']:>5} "
            f"{rate(ex['fn'], fn_den):>8} {pa['fp']:>8} {f'{flown}/{tried}':>9} {time.perf_counter() - t0:>5.0f} {cpu:>6.0f}"
        )
    if notes:
        print()
        print("exact mode's strict FPs and failed replays:")
        print("\n".join(notes))
    return 1 if moves and bad else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", type=int, default=500)
    ap.add_argument("--seed0", type=int, default=1000)
    ap.add_argument("--epsilon", type=float, default=0.05, help="cells; the borderline test")
    ap.add_argument(
        "--replay-sample", type=int, default=3, help="true positives replayed per level and mode"
    )
    ap.add_argument("--dt", type=float, default=DEFAULT_DT)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument(
        "--factor", type=int, default=1, help="PAA*'s granularity (the truth is continuous)"
    )
    ap.add_argument("--no-examples", action="store_true")
    ap.add_argument(
        "--tiles",
        action="store_true",
        help="sprinkle one-way platforms and hazards on the generated levels",
    )
    ap.add_argument("--list", action="store_true", help="list every FP and FN of both readings")
    ap.add_argument("--mechanic", choices=sorted(MECHANICS), default="none",
                    help="apply one of issue 10's mechanics to every profile")
    ap.add_argument("--mechanics", action="store_true",
                    help="instead: the exact mode's strict FP/FN per mechanic (one suite run each)")
    ap.add_argument("--moves", action="store_true",
                    help="instead: the exact mode's strict FP/FN per move of issue 11 (ladders, "
                    "drop-through, springs, wrap), on --mechanic's physics")
    ap.add_argument("--only", nargs="+", choices=sorted(MOVES), help="with --moves: these moves' rows only")
    ap.add_argument("--json", type=Path)
    ap.add_argument(
        "--dt-study",
        type=int,
        metavar="N",
        help="instead: ground truth at 5 step sizes on N levels",
    )
    a = ap.parse_args(argv)
    if a.dt_study:
        dt_study(a.dt_study, a.seed0, a.jobs)
        return 0

    if a.mechanics or a.moves:
        return mechanics_table(a, argv, moves=a.moves)
    t0 = time.perf_counter()
    items = [
        (name, spec, prof, agent, bottom, a.epsilon, a.replay_sample, a.dt, a.factor, a.mechanic)
        for name, spec, prof, agent, bottom in suite(a.levels, a.seed0, a.tiles)
        if not (a.no_examples and spec[0] == "file")
    ]
    if a.jobs > 1:
        with multiprocessing.Pool(a.jobs) as pool:
            results = pool.map(run_level, items, chunksize=4)
    else:
        results = [run_level(it) for it in items]
    wall = time.perf_counter() - t0

    info = machine_info()
    print(
        f"machine: {info['platform']}, {info['implementation']} {info['python']}, cpu_count={info['cpu_count']}, numpy {info['numpy']}"
    )
    warning = chain_warning()
    if warning:
        print(warning)
    cmd = "python benchmarks/fpfn.py " + " ".join(argv if argv is not None else sys.argv[1:])
    print(f"command: {cmd.strip()}")
    print(
        f"suite: {sum(1 for r in results if not r['name'].startswith('examples/'))} generated levels (seeds {a.seed0}..{a.seed0 + a.levels - 1}) "
        f"+ {sum(1 for r in results if r['name'].startswith('examples/'))} examples; PAA* factor {a.factor}; dt = 1/{round(1 / a.dt)} s; borderline epsilon = {a.epsilon} cells"
    )
    print()
    groups = {
        "generated": [r for r in results if not r["name"].startswith("examples/")],
        "examples": [r for r in results if r["name"].startswith("examples/")],
    }
    summary = {}
    header = f"{'set':<10} {'reading':<8} {'mode':<6} {'pairs':>6} {'true':>6} {'PAA*':>6} {'FP':>5} {'FN':>5} {'FP rate':>8} {'FN rate':>8} {'border':>6}"
    print(header)
    print("-" * len(header))
    for gname, rs in groups.items():
        if not rs:
            continue
        for reading in READINGS:
            for mode in MODES:
                tot = Counter()
                for r in rs:
                    tot.update(r["rows"][(mode, reading)])
                neg = tot["pairs"] - tot["true"]
                fp_den = neg - tot["borderline_false"]
                fn_den = tot["true"] - tot["borderline_true"]
                summary[(gname, reading, mode)] = dict(tot)
                print(
                    f"{gname:<10} {reading:<8} {mode:<6} {tot['pairs']:>6} {tot['true']:>6} {tot['said']:>6} {tot['fp']:>5} {tot['fn']:>5} "
                    f"{rate(tot['fp'], fp_den):>8} {rate(tot['fn'], fn_den):>8} {tot['borderline']:>6}"
                )
    print()
    rep = Counter()
    for r in results:
        rep.update(r["replays"])
    print("replays in the simulator (PAA* path -> controller -> simulator):")
    for mode in MODES:
        tp_n = rep[(mode, "tp", "executed")] + rep[(mode, "tp", "failed")]
        fp_n = rep[(mode, "fp", "executed")] + rep[(mode, "fp", "failed")]
        print(
            f"  {mode:<6} true positives: {rep[(mode, 'tp', 'executed')]}/{tp_n} executed ({rep[(mode, 'tp', 'aligned')]} with every landing aligned); "
            f"strict FPs: {rep[(mode, 'fp', 'failed')]}/{fp_n} fail, {rep[(mode, 'fp', 'edge-only')]} fly only by overhanging an edge"
        )
        bad_path, ctrl = rep[(mode, "tp-bad-path")], rep[(mode, "tp-controller")]
        if bad_path or ctrl:
            print(
                f"         true positives not executed: {bad_path} whose PAA* path has a jump the exact sweep cannot land "
                f"(the verdict holds by another route), {ctrl} with every jump landable (controller failures)"
            )
    for r in results:
        for d in r["tp_failures"]:
            (x1, y1), (x2, y2) = d["pair"]
            print(
                f"    {d['mode']:<6} {r['name']:<28} {x1},{y1} -> {x2},{y2}: {d['cause']}; {d['divergence']}"
            )
    print()
    causes = Counter()
    for r in results:
        for d in r["fp_details"]:
            causes[(d["mode"], d["cause"])] += 1
    print("strict FPs by cause (first jump on the PAA* path that the exact sweep cannot land):")
    for (mode, cause), n in sorted(causes.items()):
        print(f"  {mode:<6} {n:>5}  {cause}")
    print()
    print("every strict FP:" if any(r["fp_details"] for r in results) else "no strict FP.")
    for r in results:
        for d in r["fp_details"]:
            (x1, y1), (x2, y2) = d["pair"]
            replay = (
                "replay executed" + ("" if d["aligned"] else " (edge only)")
                if d["executed"]
                else f"replay fails: {d['divergence']}"
            )
            print(
                f"  {d['mode']:<6} {r['name']:<28} {x1},{y1} -> {x2},{y2}  H={r['profile'][0]:g} D={r['profile'][1]:g} "
                f"{r['agent'][0]}x{r['agent'][1]} {r['bottom']}: {d['cause']}; {replay}"
            )
    print()
    print("every strict FN:" if any(r["fn_details"] for r in results) else "no strict FN.")
    for r in results:
        for d in r["fn_details"]:
            (x1, y1), (x2, y2) = d["pair"]
            print(
                f"  {d['mode']:<6} {r['name']:<28} {x1},{y1} -> {x2},{y2}  H={r['profile'][0]:g} D={r['profile'][1]:g} "
                f"{r['agent'][0]}x{r['agent'][1]} {r['bottom']}: {d['cause']}"
            )
    if a.list:
        print()
        print("every FP and FN (both readings):")
        for r in results:
            for kind in ("fps", "fns"):
                for mode, reading, ((x1, y1), (x2, y2)) in r[kind]:
                    print(
                        f"  {kind[:-1].upper()} {mode:<6} {reading:<8} {r['name']:<28} {x1},{y1} -> {x2},{y2}"
                    )
    tim = Counter()
    for r in results:
        tim.update(r["timing"])
    print()
    print(
        f"time: {wall:.1f} s wall on {a.jobs} job(s); summed over levels: paper {tim['paper']:.1f} s, exact {tim['exact']:.1f} s, "
        f"ground truth {tim['truth']:.1f} s, replays {tim['replay']:.1f} s"
    )
    if a.json:
        a.json.write_text(
            json.dumps(
                {
                    "machine": info,
                    "command": cmd,
                    "wall_s": wall,
                    "summary": [
                        {"set": k[0], "reading": k[1], "mode": k[2], **v}
                        for k, v in summary.items()
                    ],
                    "levels": [
                        {
                            **{k: v for k, v in r.items() if k not in ("rows", "replays")},
                            "rows": [
                                {"mode": k[0], "reading": k[1], **v} for k, v in r["rows"].items()
                            ],
                            "replays": [{"key": list(k), "n": v} for k, v in r["replays"].items()],
                        }
                        for r in results
                    ],
                },
                indent=1,
                default=list,
            )
        )
    # A consistency failure: a replay that the truth says must be flyable and is not.
    bad = (
        rep[("exact", "tp-bad-path")]
        + rep[("exact", "tp-controller")]
        + rep[("paper", "tp-controller")]
    )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
