"""The memory budget (``--max-memory``): a level's memory is estimated before the search
allocates it, a level over the budget is refused with the estimate, and the process's address
space is capped at the budget so that an estimate that was wrong ends in a clean
``MemoryError`` — reported as one ``error:`` line for that file — never in the kernel's OOM
killer (issue 17).

The budget is *extra* memory above what the process holds when the command starts (Python,
numpy and paastar's own modules: about 100 MB), per process: with ``--jobs N`` each worker
has it. The default is half the machine's physical memory (:data:`DEFAULT_SHARE`), or
:data:`FALLBACK_BUDGET` where that cannot be read.

The estimate, in two steps (constants measured on the examples and generated levels, with
``tracemalloc``; see the README's hardening section):

1. before the problem is built: :data:`BYTES_PER_CELL` for each search cell (``factor``
   squared per level cell) — the collision grids, the filters' Python look-up lists and the
   jump graph's padded grids;
2. before the ground graph is built (``check``'s fast engine): :data:`BYTES_PER_REACH` for
   each (take-off, reached cell) pair, the number of pairs extrapolated from the reachable
   sets of up to :data:`SAMPLES` take-off cells spread over the level.
"""

from __future__ import annotations

import os
import re

ENV = "PAASTAR_MAX_MEMORY"  # how --max-memory reaches the pipeline and --jobs workers
DEFAULT_SHARE = 0.5  # of the machine's physical memory
FALLBACK_BUDGET = 4 * 1024**3
BYTES_PER_CELL = 128  # bytes a search cell costs before any search (step 1; measured 99-120)
BYTES_PER_REACH = 170  # bytes a (take-off, reached cell) pair costs in the ground graph (step 2; measured 143-180)
WALK_OFFS = 1.5  # pairs of jumps and walk-offs together, per sampled jump pair (measured 1.0-2.0)
SAMPLES = 24
MIN_BUDGET = 64 * 1024**2
# The address-space cap leaves this much above the budget: the C allocator reserves address
# space (glibc: 64 MiB arenas) long before it uses it, and a cap at the budget itself would
# refuse small levels.
ALLOCATOR_SLACK = 512 * 1024**2

_UNITS = {"": 1, "B": 1, "K": 1024, "M": 1024**2, "G": 1024**3, "T": 1024**4}


def parse_size(text: str) -> int:
    """``"2G"``, ``"1500M"``, ``"2GiB"``, ``"512MB"`` or a number of bytes.

    >>> parse_size("2G"), parse_size("1.5GiB"), parse_size("100000000")
    (2147483648, 1610612736, 100000000)
    """
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([KMGT]?)(?:i?B)?\s*", text, flags=re.IGNORECASE)
    if not m:
        raise ValueError(f"--max-memory must be a size such as 2G, 1500M or 2GiB, got {text!r}")
    value = int(float(m.group(1)) * _UNITS[m.group(2).upper()])
    if value < MIN_BUDGET:
        raise ValueError(f"--max-memory must be at least {show_size(MIN_BUDGET)}, got {text!r}")
    return value


def show_size(n: float) -> str:
    """A size for a message.

    >>> show_size(3 * 1024**3), show_size(5 * 1024**2)
    ('3.0 GiB', '5 MiB')
    """
    if n >= 1024**3:
        return f"{n / 1024**3:.1f} GiB"
    return f"{n / 1024**2:.0f} MiB"


def machine_memory() -> int | None:
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def default_budget() -> int:
    total = machine_memory()
    return int(total * DEFAULT_SHARE) if total else FALLBACK_BUDGET


def budget() -> int:
    """The budget of this run: ``--max-memory`` (passed on in :data:`ENV`), else the default."""
    raw = os.environ.get(ENV)
    if raw:
        try:
            return parse_size(raw)
        except ValueError:
            pass
    return default_budget()


def over_budget(what: str, estimate: float, limit: int) -> str | None:
    """The refusal message, or ``None`` when ``estimate`` fits in ``limit``."""
    if estimate <= limit:
        return None
    return (
        f"{what} needs about {show_size(estimate)} (estimate), over the --max-memory budget of "
        f"{show_size(limit)}; raise --max-memory, or lower --factor"
    )


def grid_estimate(width: int, height: int, factor: int) -> int:
    """Step 1: bytes for a ``width`` x ``height`` level's search cells at ``factor``."""
    return width * height * factor * factor * BYTES_PER_CELL


def reach_estimate(problem) -> int:
    """Step 2: bytes for the ground graph of ``problem`` (its filter context built, no
    search yet): take-off cells x the mean size of a sample of their reachable sets (the
    exact sweep's, which the paper mode's relative states track closely)."""
    import numpy as np

    from .search.filters.jump_trajectory_exact import tables

    ground = np.flatnonzero(np.asarray(problem.body.ground, dtype=bool).ravel())
    if len(ground) == 0:
        return 0
    t = tables(problem.ctx)
    picks = ground[np.linspace(0, len(ground) - 1, min(SAMPLES, len(ground))).astype(int)]
    sizes = []
    for flat in picks.tolist():
        gy, gx = divmod(flat, t.w)
        aligned, near = t._reach(gx, gy, problem.ctx.jump_v0y)  # uncached: no cache growth
        sizes.append(len(aligned) + len(near) + 1)
    return int(WALK_OFFS * len(ground) * (sum(sizes) / len(sizes)) * BYTES_PER_REACH)


class AddressSpaceLimit:
    """Cap this process's address space at its current size plus ``extra`` bytes (soft
    ``RLIMIT_AS``; never above the hard limit), restored on exit, so that allocating past
    the budget raises ``MemoryError`` instead of inviting the OOM killer."""

    def __init__(self, extra: int) -> None:
        self.extra = extra
        self.saved: tuple[int, int] | None = None

    def __enter__(self) -> AddressSpaceLimit:
        try:
            import resource

            soft, hard = resource.getrlimit(resource.RLIMIT_AS)
            want = _address_space() + self.extra + ALLOCATOR_SLACK
            if hard != resource.RLIM_INFINITY:
                want = min(want, hard)
            if soft == resource.RLIM_INFINITY or want < soft:
                resource.setrlimit(resource.RLIMIT_AS, (want, hard))
                self.saved = (soft, hard)
        except (ImportError, ValueError, OSError):  # not POSIX, or not allowed: no cap
            self.saved = None
        return self

    def __exit__(self, *exc: object) -> None:
        if self.saved is not None:
            import resource

            try:
                resource.setrlimit(resource.RLIMIT_AS, self.saved)
            except (ValueError, OSError):
                pass


def _address_space() -> int:
    """This process's current virtual size in bytes (``/proc/self/statm``), 0 if unknown."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[0])
        return pages * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0
