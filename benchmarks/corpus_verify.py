"""``--verify`` on the VGLC corpus's ladder and wrap games: for each Mega Man and Kid Icarus
level in ../shared/corpus (absent: nothing to do), PAA* paths from the spawn to N seeded
cells of VGLC's reference route (those paastar reaches), each flown by the controller and
by its input script alone, in the default mode (the corpus tests' settings).

    PYTHONPATH=. python benchmarks/corpus_verify.py            # 20 route cells per level
    PYTHONPATH=. python benchmarks/corpus_verify.py -n 8 megaman
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "corpus"))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))  # this checkout's package, installed or not

from test_vglc import VGLC, _levels, checked, reference_cells  # noqa: E402

from paastar_cli.sim.verify import verify_route  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("games", nargs="*", default=["megaman", "kid_icarus"])
    ap.add_argument("-n", type=int, default=20, help="route cells per level")
    a = ap.parse_args(argv)
    if not VGLC.is_dir():
        print(f"no corpus at {VGLC}")
        return 0
    total = flown = 0
    for game in a.games:
        for g, name in _levels(game):
            t0 = time.process_time()
            loaded, _, report = checked(g, name)
            reach = {c: ps.reachable for ps in report.platforms for c in ps.platform.cells}
            route = sorted(c for c in reference_cells(g, name) if reach.get(c))
            sample = random.Random(name).sample(route, min(a.n, len(route)))
            bad = []
            for c in sample:
                r = loaded.problem.paastar(loaded.spawn, c)
                if not r.found:
                    bad.append((c, "search " + r.status))
                    continue
                v = verify_route(loaded.problem, r, margins=False)
                if not v.executed:
                    bad.append((c, v.divergence.reason if v.divergence else (v.reason or "the script's replay")))
            ok = len(sample) - len(bad)
            total, flown = total + len(sample), flown + ok
            print(f"{g}/{name}: {ok}/{len(sample)} executed, {time.process_time() - t0:.0f} CPU s", flush=True)
            for c, why in bad:
                print(f"    {c}: {why}", flush=True)
    print(f"total: {flown}/{total} executed")
    return 0 if flown == total else 1


if __name__ == "__main__":
    sys.exit(main())
