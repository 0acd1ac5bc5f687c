"""The exact trajectory's sweep (:mod:`.jump_trajectory_exact`) for many take-off cells at
once, with numpy: the batch form the ground-graph builder uses.

The scalar sweep (``_Exact._reach``) follows one take-off's air time as a union of x
intervals from one grid-line instant to the next. Take-offs in the same row with the same
take-off speed go through the *same* instants (same times, same rows, same phases: the
vertical motion does not depend on x), and at each instant every take-off's intervals meet
the same row of the same run tables. So this module runs the scalar algorithm step for step
on arrays of intervals, one row of take-offs (and one plan of horizontal motion) at a time:
the same float operations in the same order per interval, hence the same sets. A bonk
starts a new piece at its own instant; the take-offs that bonk at the same row and time go
on together. ``tests/search/test_exact_sweep.py`` holds the two to identical sets.
"""

from __future__ import annotations

import numpy as np

from ...physics import BALLISTIC_SPEEDS, EPS

DELTA = 1e-7  # as in jump_trajectory_exact: open ends of x intervals are stored this far inside


def _arrays(runs) -> tuple[np.ndarray, np.ndarray]:
    """A :class:`_Runs` as float arrays (starts, ends), cached on it."""
    got = getattr(runs, "_np", None)
    if got is None:
        got = (np.asarray(runs.starts, dtype=np.float64), np.asarray(runs.ends, dtype=np.float64))
        runs._np = got
    return got


def _merge(own: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """Per owner, the scalar ``_merge``: sort by (lo, hi), join an interval to the previous one
    when it starts within ``EPS * 0.01`` of the joined interval's end."""
    n = len(lo)
    if n <= 1:
        return own, lo, hi
    order = np.lexsort((hi, lo, own))
    own, lo, hi = own[order], lo[order], hi[order]
    first = np.ones(n, dtype=bool)
    first[1:] = own[1:] != own[:-1]
    if first.all():
        return own, lo, hi
    new = first.copy()
    # The joined interval's end, carried along each owner's intervals in order (a loop over
    # the position within the owner: owners have a handful of intervals).
    top = hi.copy()
    idx = np.flatnonzero(~first)
    while len(idx):
        prev = idx - 1
        starts = lo[idx] > top[prev] + EPS * 0.01
        new[idx] = starts
        top[idx] = np.where(starts, hi[idx], np.maximum(top[prev], hi[idx]))
        nxt = idx + 1
        idx = nxt[(nxt < n)]
        idx = idx[~first[idx]]
    heads = np.flatnonzero(new)
    return own[heads], lo[heads], np.maximum.reduceat(hi, heads)


def _span(starts: np.ndarray, lo: np.ndarray, hi: np.ndarray):
    """Per interval, the runs the scalar loops visit: from ``max(bisect_right(starts, lo +
    EPS) - 1, 0)`` while ``starts[i] <= hi + EPS``."""
    i0 = np.maximum(np.searchsorted(starts, lo + EPS, side="right") - 1, 0)
    i1 = np.searchsorted(starts, hi + EPS, side="right")
    return i0, np.maximum(i1 - i0, 0)


def _pairs(i0: np.ndarray, count: np.ndarray):
    """Ragged expansion: (interval index, run index) for every run of every span."""
    which = np.repeat(np.arange(len(i0)), count)
    offsets = np.arange(len(which)) - np.repeat(np.cumsum(count) - count, count)
    return which, i0[which] + offsets


def _intersect(runs, own, lo, hi):
    """The scalar ``_Runs.intersect``, per interval (then merged per owner)."""
    starts, ends = _arrays(runs)
    if not len(starts) or not len(lo):
        return own[:0], lo[:0], hi[:0]
    i0, count = _span(starts, lo, hi)
    which, idx = _pairs(i0, count)
    a = np.maximum(lo[which], starts[idx])
    b = np.minimum(hi[which], ends[idx])
    keep = b >= a - EPS
    a = a[keep]
    return _merge(own[which][keep], a, np.maximum(a, b[keep]))


def _subtract(runs, own, lo, hi):
    """The scalar ``_Runs.subtract`` (the parts of the intervals outside every run, open gaps
    pulled in by DELTA), per interval (then merged per owner)."""
    starts, ends = _arrays(runs)
    if not len(lo):
        return own, lo, hi
    if not len(starts):
        return _merge(own, lo, hi)
    i0, count = _span(starts, lo, hi)
    which, idx = _pairs(i0, count)
    first = idx == i0[which]
    # Only the first run visited can lie wholly left of the interval (skipped).
    skipped = first & (ends[idx] < lo[which] - EPS)
    first_skipped = np.zeros(len(lo), dtype=bool)
    first_skipped[which[skipped]] = True
    # the scan position before each visited run: the interval's start (closed) at the first
    # run or after a skipped first run, else the previous run's end (open)
    after_skip = (idx == i0[which] + 1) & first_skipped[which]
    closed = first | after_skip
    prev_end = ends[np.maximum(idx - 1, 0)]
    cur = np.where(closed, lo[which], np.maximum(lo[which], prev_end))
    gap = ~skipped & (starts[idx] > cur + EPS)
    left = np.where(closed, cur, cur + DELTA)
    right = starts[idx] - DELTA
    gap &= right >= left
    out_own = [own[which][gap]]
    out_lo = [left[gap]]
    out_hi = [right[gap]]
    # after the last visited run
    last_closed = (count == 0) | ((count == 1) & first_skipped)
    last = ends[np.maximum(i0 + count - 1, 0)]
    cur_f = np.where(last_closed, lo, np.maximum(lo, last))
    left_f = np.where(last_closed, cur_f, cur_f + DELTA)
    tail = ((hi > cur_f + EPS) | (last_closed & (hi >= cur_f))) & (hi >= left_f)
    out_own.append(own[tail])
    out_lo.append(left_f[tail])
    out_hi.append(hi[tail])
    return _merge(np.concatenate(out_own), np.concatenate(out_lo), np.concatenate(out_hi))


def _expand(runs, own, lo, hi, reach: float, d: int, shift: bool):
    """The scalar ``_expand``: the x set after ``reach`` cells of motion inside its run."""
    starts, ends = _arrays(runs)
    if len(starts):
        i = np.searchsorted(starts, lo + EPS, side="right") - 1
        ic = np.maximum(i, 0)
        inside = (i >= 0) & (hi <= ends[ic] + EPS)
        a, b = starts[ic], ends[ic]
    else:
        inside = np.zeros(len(lo), dtype=bool)
        a = b = lo
    if shift:
        if d > 0:
            nlo, nhi = np.minimum(b, lo + reach), np.minimum(b, hi + reach)
        else:
            nlo, nhi = np.maximum(a, lo - reach), np.maximum(a, hi - reach)
    elif d > 0:
        nlo, nhi = lo, np.minimum(b, hi + reach)
    elif d < 0:
        nlo, nhi = np.maximum(a, lo - reach), hi
    else:
        nlo, nhi = np.maximum(a, lo - reach), np.minimum(b, hi + reach)
    return _merge(own, np.where(inside, nlo, lo), np.where(inside, nhi, hi))


class _Out:
    """What the sweeps found: landing cells and air-cell runs, per take-off (relative)."""

    def __init__(self) -> None:
        self.cell_take: list[np.ndarray] = []
        self.cell_dx: list[np.ndarray] = []
        self.cell_dy: list[np.ndarray] = []
        self.run_take: list[np.ndarray] = []
        self.run_dy: list[np.ndarray] = []
        self.run_a: list[np.ndarray] = []
        self.run_b: list[np.ndarray] = []

    @staticmethod
    def _cat(parts: list[np.ndarray]) -> np.ndarray:
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)

    def arrays(self):
        """(take, dx, dy) of the landings and (take, dy, dx0, dx1) of the air-cell runs."""
        c = self._cat
        return (c(self.cell_take), c(self.cell_dx), c(self.cell_dy)), (
            c(self.run_take), c(self.run_dy), c(self.run_a), c(self.run_b))


def sweep_all(t, gx: np.ndarray, gy: np.ndarray, v0y: float):
    """``t._reach(gx[k], gy[k], v0y)`` for every take-off ``k`` at once (``t``: the exact
    filter's tables). Returns ``((take, dx, dy), (take, dy, dx0, dx1))``: the landing cells
    and the air-cell runs (relative to take-off, with repeats) of every take-off."""
    p = t.physics
    top = p.run_speed
    if p.air_control == "none":
        shift = True
        n = BALLISTIC_SPEEDS
        plans = [(d, top * k / n) for d in (1, -1) for k in range(n, -1, -1)]
    else:
        shift = False
        plans = [(d, top) for d in ((0,) if p.air_control == "full" else (1, -1))]
    gx = np.asarray(gx, dtype=np.int64)
    gy = np.asarray(gy, dtype=np.int64)
    h, w = t.h, t.w
    ground = np.zeros((h, w + 2), dtype=bool)  # padded by a column each side: x = -1, w
    ground[:, 1:-1] = np.asarray(t.ground, dtype=bool)
    valid = np.zeros((h, w + 2), dtype=bool)
    valid[:, 1:-1] = np.asarray(t.valid, dtype=bool)
    hang = np.asarray(t.hang, dtype=bool)
    on_ground = ground[gy, gx + 1]
    cols = [np.asarray(c, dtype=np.float64) for c in t.ground_cols]
    out = _Out()
    v_start = 0.0 if v0y >= 0 else v0y
    # Take-offs in rows with fewer than MIN_GROUP of them: numpy's per-call cost is more than
    # the scalar sweep's per-take-off cost there (a tall, narrow level has many such rows).
    rows, counts = np.unique(gy, return_counts=True)
    few = set(rows[counts < MIN_GROUP].tolist())
    if p.coyote_time > 0 or p.run_acceleration is not None or v0y > 0:
        # Coyote jumps, run-up speed caps per take-off and wall-slide releases are only in
        # the scalar sweep (issue 10's mechanics): every take-off goes there.
        few = set(rows.tolist())
    for d, speed in plans:
        # The starts of every take-off, as the scalar sweep lists them.
        take_parts, x_parts = [], []
        if v0y < 0:
            take_parts.append(np.arange(len(gx)))
            x_parts.append(gx)
        else:
            for side in ((1, -1) if d == 0 else (d,)):
                x = gx + side
                ok = on_ground & valid[gy, x + 1] & ~ground[gy, x + 1]
                take_parts.append(np.flatnonzero(ok))
                x_parts.append(x[ok])
            hold = on_ground & hang[gy, gx]
            take_parts.append(np.flatnonzero(hold))
            x_parts.append(gx[hold])
            air = ~on_ground
            take_parts.append(np.flatnonzero(air))
            x_parts.append(gx[air])
        take = np.concatenate(take_parts)
        xs = np.concatenate(x_parts).astype(np.float64)
        # pending pieces: (level, t0, v) -> (take-off of each owner, owner ids, lo, hi)
        pending: dict[tuple[int, float, float], list] = {}
        for row in np.unique(gy[take]).tolist():
            sel = gy[take] == row
            k = take[sel]
            if row in few:
                continue  # a row of few take-offs: the scalar sweep is cheaper (below)
            pending[(row, 0.0, v_start)] = [(k, np.arange(len(k)), xs[sel], xs[sel].copy())]
        while pending:
            key = next(iter(pending))
            parts = pending.pop(key)
            owners_take, base = [], 0
            own_l, lo_l, hi_l = [], [], []
            for tk, ow, lo, hi in parts:
                owners_take.append(tk)
                own_l.append(ow + base)
                lo_l.append(lo)
                hi_l.append(hi)
                base += len(tk)
            otake = np.concatenate(owners_take)
            own, lo, hi = np.concatenate(own_l), np.concatenate(lo_l), np.concatenate(hi_l)
            _piece(t, key, otake, own, lo, hi, d, speed, shift, gx, gy, cols, out, pending)
    if few:
        _scalar(t, gx, gy, v0y, few, out)
    return out.arrays()


# A row of take-offs is swept with numpy from this many take-offs on. numpy's cost per call
# (tens of microseconds per instant) only pays off on wide rows: sweeping the jump and the
# walk-off of every take-off took (CPU s, all-numpy / this split / all-scalar) 2.03 / 0.40 /
# 0.40 on a generated 126 x 172 level (6 take-offs a row), 7.13 / 3.37 / 3.22 on 200 x 200
# (18 a row), 0.104 / 0.085 / 0.120 on 200 x 15 (40 a row) and 0.017 / 0.008 / 0.072 on
# VGLC 1-1 at factor 2 (403 in its floor row).
MIN_GROUP = 48


def _scalar(t, gx: np.ndarray, gy: np.ndarray, v0y: float, rows: set[int], out: _Out) -> None:
    """The scalar sweep of the take-offs in ``rows``, into ``out``'s arrays."""
    for k in np.flatnonzero(np.isin(gy, list(rows))).tolist():
        cells, near = t._reach(int(gx[k]), int(gy[k]), v0y)
        if cells:
            c = np.array(sorted(cells), dtype=np.int64)
            out.cell_take.append(np.full(len(c), k, dtype=np.int64))
            out.cell_dx.append(c[:, 0])
            out.cell_dy.append(c[:, 1])
        if near:
            r = np.array(near, dtype=np.int64)
            out.run_take.append(np.full(len(r), k, dtype=np.int64))
            out.run_dy.append(r[:, 0])
            out.run_a.append(r[:, 1])
            out.run_b.append(r[:, 2])


def _piece(t, key, otake, own, lo, hi, d, v0x, shift, gx, gy, cols, out: _Out, pending) -> None:
    """The scalar ``_Exact._piece`` for every owner of one piece key at once."""
    level, t0, v = key
    h = t.h
    prev = None
    for tm, row, phase in t._instants(level, t0, v):
        take = otake[own]
        ox = gx[take]
        oy = gy[take]
        if prev is not None:
            own, lo, hi = _expand(prev[1], own, lo, hi, v0x * (tm - prev[0]), d, shift)
            take, ox, oy = otake[own], gx[otake[own]], gy[otake[own]]
            # the air cells of the stretch just flown, in its two rows
            _near_rows(out, take, ox, oy, prev[2], lo, hi)
        if phase == "down" and 0 <= row < h and len(cols[row]):
            _landings(out, cols[row], take, ox, oy, row, lo, hi)
        if prev is None or not (prev[2] <= row <= prev[2] + 1):
            # (else the stretch just flown recorded this row with these intervals already)
            _near_row(out, take, ox, oy, row, lo, hi)
        if phase == "down" or phase == "apex":
            band, top_row = t.pair_runs(row), row
            own, lo, hi = _intersect(t.down_runs(row), own, lo, hi)
        else:
            band, top_row = t.pair_runs(row - 1), row - 1
            bo, blo, bhi = _subtract(t.solid_pair_runs(row - 1), own, lo, hi)
            if len(bo):
                # Each owner's bonked part is a new piece from (row, tm), at rest.
                uniq, inv = np.unique(bo, return_inverse=True)
                pending.setdefault((row, tm, 0.0), []).append((otake[uniq], inv, blo, bhi))
            own, lo, hi = _intersect(band, own, lo, hi)
        if not len(own):
            return
        prev = (tm, band, top_row)


def _near_rows(out: _Out, take, ox, oy, top_row: int, lo, hi) -> None:
    """Air cells of a stretch between rows ``top_row`` and ``top_row + 1`` (relative)."""
    _near_row(out, take, ox, oy, top_row, lo, hi)
    _near_row(out, take, ox, oy, top_row + 1, lo, hi)


def _near_row(out: _Out, take, ox, oy, row: int, lo, hi) -> None:
    a = np.floor(lo - 1 + EPS) + 1
    b = np.ceil(hi + 1 - EPS) - 1
    keep = b >= a
    if keep.any():
        out.run_take.append(take[keep])
        out.run_dy.append(row - oy[keep])
        out.run_a.append(a[keep].astype(np.int64) - ox[keep])
        out.run_b.append(b[keep].astype(np.int64) - ox[keep])


def _landings(out: _Out, cols, take, ox, oy, row: int, lo, hi) -> None:
    i = np.searchsorted(cols, np.ceil(lo - EPS), side="left")
    j = np.searchsorted(cols, np.floor(hi + EPS), side="right")
    count = np.maximum(j - i, 0)
    if not count.any():
        return
    which, idx = _pairs(i, count)
    out.cell_take.append(take[which])
    out.cell_dx.append(cols[idx].astype(np.int64) - ox[which])
    out.cell_dy.append(row - oy[which])
