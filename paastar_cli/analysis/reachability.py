"""Which ledges reach which, in a form linear in the answer's structure (issue 13, target 6).

The ordered pairs of ledges ``(a, b)`` with ``b`` reachable from ``a`` are quadratic in the
ledges (1,112 ledges: 371,699 pairs). Reachability is transitive, so the same answer is
held by the *condensation*: the ledges split into **groups** of mutually reachable ledges
(the strongly connected components of the relation), and the groups form a DAG. A group
reaches another when there is a path between them; :attr:`LedgeReachability.edges` is the
DAG's transitive reduction (the fewest group-to-group edges whose closure is the relation),
so the record grows with the groups and the edges, not with the pairs. The full pair list
is derived on request (:meth:`LedgeReachability.pairs`, a generator).

Groups are numbered in topological order: a group only ever reaches groups with a larger
number. Each group's reach is one Python integer used as a bit set (bit ``j`` set: reaches
group ``j``), so the closure of a DAG of ``G`` groups costs ``G`` words per group at most.

Two builders: :func:`from_pairs` (for an engine that answers pair by pair, the paper's
protocol) and :func:`from_graph` (the ground graph's own condensation, linear in its nodes
and edges; tests hold the two to the same answer).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field

from ..levels.model import Cell

Pair = tuple[Cell, Cell]


@dataclass(frozen=True)
class LedgeReachability:
    """The reachability relation on ``ledges`` as groups and a DAG between them."""

    ledges: tuple[Cell, ...]
    groups: tuple[tuple[int, ...], ...]  # ledge indices per group, topological order
    reach: tuple[int, ...]  # per group: bit set of the *other* groups it reaches
    _edges: list = field(default_factory=list, compare=False, repr=False)
    group_of: list[int] = field(default_factory=list, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not self.group_of:  # per ledge index, the index of its group
            out = [0] * len(self.ledges)
            for g, members in enumerate(self.groups):
                for i in members:
                    out[i] = g
            self.group_of.extend(out)

    @property
    def edges(self) -> list[tuple[int, int]]:
        """The transitive reduction of the group DAG: ``(i, j)`` when group ``i`` reaches
        group ``j`` and through no other group. Its closure is :attr:`reach`.

        With groups in topological order, the lowest group ``i`` reaches that is not yet
        covered is reached through no other (anything reaching it has a lower number, and is
        either covered — then so is it — or lower still), so each direct edge costs one step.
        """
        if not self._edges and any(self.reach):
            out: list[tuple[int, int]] = []
            reach = self.reach
            for i, r in enumerate(reach):
                covered = 0
                rest = r
                while rest:
                    j = (rest & -rest).bit_length() - 1
                    out.append((i, j))
                    covered |= reach[j] | (1 << j)
                    rest = r & ~covered
            self._edges.extend(out)
        return list(self._edges)

    @property
    def pair_count(self) -> int:
        """How many ordered pairs ``(a, b)``, ``a != b``, have ``b`` reachable from ``a``."""
        sizes = [len(m) for m in self.groups]
        total = sum(k * (k - 1) for k in sizes)
        for i, r in enumerate(self.reach):
            while r:
                low = r & -r
                total += sizes[i] * sizes[low.bit_length() - 1]
                r ^= low
        return total

    def reached(self, ledge_index: int) -> list[int]:
        """The ledge indices reachable from ledge ``ledge_index`` (itself left out), in
        ledge order."""
        g = self.group_of[ledge_index]
        out = [i for i in self.groups[g] if i != ledge_index]
        r = self.reach[g]
        while r:
            low = r & -r
            out.extend(self.groups[low.bit_length() - 1])
            r ^= low
        return sorted(out)

    def pairs(self) -> Iterator[Pair]:
        """Every reachable ordered pair ``(a, b)``, ``a != b``, by ``a`` then ``b`` in ledge
        order, generated one at a time (never held whole)."""
        group_of = self.group_of
        ledges = self.ledges
        cache: dict[int, list[int]] = {}
        for a in range(len(ledges)):
            g = group_of[a]
            targets = cache.get(g)
            if targets is None:
                targets = cache[g] = self.reached(a) + ([a] if len(self.groups[g]) > 1 else [])
                targets.sort()
            for b in targets:
                if b != a:
                    yield ledges[a], ledges[b]

    def reaches(self, a: int, b: int) -> bool:
        """Whether ledge index ``b`` is reachable from ledge index ``a`` (``a != b``)."""
        group_of = self.group_of
        ga, gb = group_of[a], group_of[b]
        return ga == gb or bool(self.reach[ga] >> gb & 1)

    def reached_by_others(self) -> list[bool]:
        """Per ledge index, whether some *other* ledge reaches it."""
        into = 0
        for r in self.reach:
            into |= r
        group_of = self.group_of
        return [len(self.groups[g]) > 1 or bool(into >> g & 1) for g in group_of]


def strong_components(nodes: Sequence[int], succ: Callable[[int], Iterable[int]]) -> tuple[dict[int, int], int]:
    """Tarjan's strongly connected components, iterative (no recursion limit). Returns the
    component of every node and the number of components; components are numbered in the
    order Tarjan completes them, which is a *reverse* topological order (a component only
    has edges to components with a smaller number)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    comp: dict[int, int] = {}
    stack: list[int] = []
    on_stack: set[int] = set()
    counter = 0
    ncomp = 0
    for root in nodes:
        if root in index:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        work = [(root, iter(succ(root)))]
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(succ(w))))
                    advanced = True
                    break
                if w in on_stack and index[w] < low[v]:
                    low[v] = index[w]
            if advanced:
                continue
            work.pop()
            if work:
                u = work[-1][0]
                if low[v] < low[u]:
                    low[u] = low[v]
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp[w] = ncomp
                    if w == v:
                        break
                ncomp += 1
    return comp, ncomp


@dataclass(frozen=True)
class Condensation:
    """A graph's strongly connected components: ``comp[node]``, numbered in reverse
    topological order (see :func:`strong_components`), and each component's nodes."""

    adj: dict[int, list[int]]
    comp: dict[int, int]
    members: list[list[int]]

    @classmethod
    def of(cls, adj: dict[int, list[int]]) -> Condensation:
        """The condensation of ``adj`` (node -> successors; every node a key)."""
        comp, ncomp = strong_components(list(adj), lambda n: adj.get(n, ()))
        members: list[list[int]] = [[] for _ in range(ncomp)]
        for n, c in comp.items():
            members[c].append(n)
        return cls(adj, comp, members)


def from_graph(
    ledges: Sequence[Cell],
    graph: dict[int, list[int]] | Condensation,
    node_of: Callable[[Cell], int | None],
    sources_of: Callable[[Cell], Iterable[int]],
) -> LedgeReachability:
    """The relation on ``ledges`` read off a graph (node -> successors, or its
    :class:`Condensation`): ledge ``a`` reaches ``b`` when ``b``'s node (``node_of``; None:
    not a node, never reached) is reachable from one of ``sources_of(a)`` (for a ledge that
    is a node, itself). Linear in the graph plus one bit-set union per condensation edge."""
    cond = graph if isinstance(graph, Condensation) else Condensation.of(graph)
    adj, comp, members = cond.adj, cond.comp, cond.members
    ncomp = len(members)
    nodes = [node_of(c) for c in ledges]
    # Ledges that are graph nodes: one group per component holding some; the others (not a
    # node: reached by nothing) one group each, first in the order (nothing reaches them).
    loose = [i for i, n in enumerate(nodes) if n is None or n not in comp]
    by_comp: dict[int, list[int]] = {}
    for i, n in enumerate(nodes):
        if n is not None and n in comp:
            by_comp.setdefault(comp[n], []).append(i)
    # Topological order: a larger Tarjan number is upstream, so it comes first.
    ordered = sorted(by_comp, reverse=True)
    group_bit = {c: 1 << (len(loose) + k) for k, c in enumerate(ordered)}
    # Per component, the bit set of ledge groups reachable from it (its own included), in
    # Tarjan's order: every successor component is done before its predecessors.
    down = [0] * ncomp
    for c in range(ncomp):
        bits = group_bit.get(c, 0)
        for n in members[c]:
            for m in adj.get(n, ()):
                cm = comp[m]
                if cm != c:
                    bits |= down[cm]
        down[c] = bits
    groups: list[tuple[int, ...]] = [(i,) for i in loose]
    reach: list[int] = []
    for i in loose:
        bits = 0
        for s in sources_of(ledges[i]):
            if s in comp:
                bits |= down[comp[s]]
        reach.append(bits)
    for c in ordered:
        groups.append(tuple(by_comp[c]))
        reach.append(down[c] & ~group_bit[c])
    return LedgeReachability(tuple(ledges), tuple(groups), tuple(reach))


def from_pairs(ledges: Sequence[Cell], pairs: Iterable[Pair]) -> LedgeReachability:
    """The relation on ``ledges`` given as its reachable ordered pairs (closed or not: the
    record holds the transitive closure of what is given)."""
    at = {c: i for i, c in enumerate(ledges)}
    adj: dict[int, list[int]] = {i: [] for i in range(len(ledges))}
    for a, b in pairs:
        adj[at[tuple(a)]].append(at[tuple(b)])  # type: ignore[index]
    return from_graph(ledges, adj, lambda c: at[c], lambda c: (at[c],))


__all__ = ["Condensation", "LedgeReachability", "from_graph", "from_pairs", "strong_components"]
