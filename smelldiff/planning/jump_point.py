"""Jump point search: optimal 8-connected search without corner cutting on a uniform-cost grid.

Jump point search (Harabor and Grastien, 2011) is A* that expands only the cells where an optimal
path may turn (jump points) and skips the symmetric paths between them. With the movement rule of
:func:`~smelldiff.planning.astar.astar_grid` (a diagonal move needs both side cells free; the rule
of the MovingAI benchmark and of Harabor and Grastien, 2014):

- a straight move stops at a cell with a forced neighbour: a free side cell whose cell behind it
  (against the move) is blocked, so that only the path through the jump point reaches it
  optimally;
- a diagonal move has no forced neighbours (both side cells are free by the rule), and stops where
  a straight move along either of its components finds a jump point;
- a straight jump point's successors are its own direction and, for each forced side, that side
  and the diagonal between; a diagonal one's are its direction and its two components.

Costs between jump points are octile distances, so on a uniform-cost grid the search returns a
path of the same cost as A*'s, with far fewer expansions on open maps. Only that case applies:
:func:`~smelldiff.planning.astar.grid_search` dispatches to it when every free cell costs the
same. The open list is a 4-ary heap (half the depth of a binary one) with lazy deletion: a cell
may sit in it more than once, and stale entries are skipped when popped. Its key is g + h (1 +
1e-12): among equal f the deeper cell comes first, which on maps of scattered obstacles (many
equal-f jump points) saves about a tenth of the expansions. The path still costs the optimum C:
the key's error bounds the cost by C (1 + 1e-12), and two different costs a + b sqrt 2 of paths of
n moves differ by at least about 1 / (2 sqrt 2 n), more than 1e-12 C for any path of under 500,000
moves. (:func:`~smelldiff.planning.astar.astar_grid` keeps an indexed heap with decrease-key
instead; the expert data set depends on its order among equal keys.) The cells of the grid carry a
one-cell blocked border, so the scans need no bounds checks. A cell's g, predecessor, search
stamp, row and column sit side by side in one record, one memory access where the search touches a
cell. :class:`JumpPointGrid` prepares a map once: the flags of the padded grid (:func:`stop_flags`:
a blocked cell, or a forced neighbour for each direction of a straight move, so that a scan reads
one byte a step) and the work records, reused by every search through a generation stamp, so a
search touches only the cells it reaches.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_SQRT2 = math.sqrt(2.0)
_TIE = 1.0 + 1e-12  # h's factor in the heap key: equal f, deeper first (module docstring)
BLOCKED, EAST, WEST, SOUTH, NORTH = 1, 2, 4, 8, 16  # stop_flags bits
# a cell's search record, with its row and column (no division where the search reads a cell)
CELL = np.dtype([("g", "f8"), ("parent", "i4"), ("state", "i4"), ("y", "i4"), ("x", "i4")], align=True)


@numba.njit(cache=True, inline="always")
def _bit(d):
    """The :func:`stop_flags` bit of a straight move along flat step ``d`` (1, -1, +row, -row)."""
    return EAST if d == 1 else WEST if d == -1 else SOUTH if d > 0 else NORTH


@numba.njit(cache=True, inline="always")
def _straight(stops, n, d, bit, t):
    """The jump point from flat cell ``n`` along flat step ``d`` (``bit``: its :func:`stop_flags`
    bit), the goal ``t`` when passed, or -1 at a blocked cell: one flag read a step."""
    while True:
        n += d
        v = stops[n]
        if v & BLOCKED:
            return -1
        if n == t:
            return n
        if v & bit:
            return n


@numba.njit(cache=True)
def _diagonal(stops, n, dx, dy, t):
    """The jump point from ``n`` along the flat steps ``dx + dy`` (each move needs both side cells
    free), or -1."""
    bx = _bit(dx)
    by = _bit(dy)
    while True:
        if (stops[n + dx] | stops[n + dy] | stops[n + dx + dy]) & BLOCKED:
            return -1
        n += dx + dy
        if n == t:
            return n
        if _straight(stops, n, dx, bx, t) >= 0 or _straight(stops, n, dy, by, t) >= 0:
            return n


@numba.njit(cache=True, inline="always")
def octile(dy, dx):
    """Octile distance in cells of a (dy, dx) >= 0 offset (also A*'s heuristic)."""
    return max(dy, dx) + (_SQRT2 - 1.0) * min(dy, dx)


@numba.njit(cache=True, inline="always")
def _keep(succ, ns, j):
    """Append jump point ``j`` to ``succ`` unless it is -1 (none); returns the new count."""
    if j >= 0:
        succ[ns] = j
        ns += 1
    return ns


@numba.njit(cache=True, inline="always")
def _successors(stops, nxp, cell, node, y, x, p, t, succ):
    """The jump points reached from ``node`` (at row ``y``, column ``x``; its predecessor ``p``, -1
    at the start; ``cell``: the search records) into ``succ``; returns how many (the pruning rules
    of the module docstring)."""
    ns = 0
    if p < 0:  # the start: every direction
        for sy in (-1, 1):
            for sx in (-1, 1):
                ns = _keep(succ, ns, _diagonal(stops, node, sx, sy * nxp, t))
        for d in (1, -1, nxp, -nxp):
            ns = _keep(succ, ns, _straight(stops, node, d, _bit(d), t))
        return ns
    py = cell[p].y
    px = cell[p].x
    sx = (x > px) - (x < px)
    sy = (y > py) - (y < py)
    if sx != 0 and sy != 0:  # reached diagonally: on, and along both components
        ns = _keep(succ, ns, _diagonal(stops, node, sx, sy * nxp, t))
        ns = _keep(succ, ns, _straight(stops, node, sx, _bit(sx), t))
        return _keep(succ, ns, _straight(stops, node, sy * nxp, _bit(sy * nxp), t))
    d = sx + sy * nxp  # reached straight: on, and towards each forced side
    side = nxp if sy == 0 else 1
    ns = _keep(succ, ns, _straight(stops, node, d, _bit(d), t))
    for sign in (-1, 1):
        o = sign * side
        if not stops[node + o] & BLOCKED and stops[node + o - d] & BLOCKED:
            ns = _keep(succ, ns, _straight(stops, node, o, _bit(o), t))
            ns = _keep(succ, ns, _diagonal(stops, node, d, o, t))
    return ns


@numba.njit(cache=True, inline="always")
def _pop(heap, size):
    """Remove the smallest key's entry of the 4-ary heap ``heap`` ((capacity, 2): key, cell as a
    float; ``size`` entries; the children of entry i are 4 i + 1 to 4 i + 4); returns (its
    cell, the new size)."""
    top = int(heap[0, 1])
    size -= 1
    if size > 0:  # sift the last entry down from the root
        lf = heap[size, 0]
        ln = heap[size, 1]
        i = 0
        while True:
            c = 4 * i + 1
            if c >= size:
                break
            best = c
            best_f = heap[c, 0]
            for k in range(c + 1, min(c + 4, size)):
                if heap[k, 0] < best_f:
                    best_f = heap[k, 0]
                    best = k
            if lf <= best_f:
                break
            heap[i, 0] = best_f
            heap[i, 1] = heap[best, 1]
            i = best
        heap[i, 0] = lf
        heap[i, 1] = ln
    return top, size


@numba.njit(cache=True, inline="always")
def _push(heap, size, f, m):
    """Add (key ``f``, cell ``m``) to a 4-ary heap with room for it; returns the new size."""
    i = size
    while i > 0:
        up = (i - 1) >> 2
        if heap[up, 0] <= f:
            break
        heap[i, 0] = heap[up, 0]
        heap[i, 1] = heap[up, 1]
        i = up
    heap[i, 0] = f
    heap[i, 1] = m
    return size + 1


@numba.njit(cache=True)
def _search(stops, nxp, s, t, cell, gen, heap):
    """Jump point search from flat cell ``s`` to ``t`` of the padded grid (row length ``nxp``; its
    :func:`stop_flags` ``stops``), with one record of ``CELL`` per cell: ``state`` is ``gen`` for a cell opened by this
    search and ``gen + 1`` for a closed one (anything else: unseen, so ``g`` and ``parent`` are
    only read where this search wrote them); ``parent`` maps each jump point to its predecessor.
    The open list is a 4-ary heap with lazy deletion (``heap``: each entry's key and cell side by
    side, so a sift reads one array). Returns (found, cost in cells, expanded, the heap, which may
    have grown)."""
    opened = gen
    closed = gen + 1
    ty = cell[t].y
    tx = cell[t].x
    cell[s].state = opened
    cell[s].g = 0.0
    cell[s].parent = -1
    heap[0, 0] = 0.0
    heap[0, 1] = s
    size = 1
    expanded = 0
    succ = np.empty(8, dtype=np.int64)
    while size > 0:
        node, size = _pop(heap, size)
        if cell[node].state == closed:
            continue  # a stale entry
        cell[node].state = closed
        expanded += 1
        if node == t:
            return True, cell[t].g, expanded, heap
        y = cell[node].y
        x = cell[node].x
        g_node = cell[node].g
        for q in range(_successors(stops, nxp, cell, node, y, x, cell[node].parent, t, succ)):
            m = succ[q]
            seen = cell[m].state
            if seen == closed:
                continue
            my = cell[m].y
            mx = cell[m].x
            ng = g_node + octile(abs(my - y), abs(mx - x))
            if seen != opened or ng < cell[m].g:
                cell[m].state = opened
                cell[m].g = ng
                cell[m].parent = node
                if size == heap.shape[0]:  # grow the heap
                    grown = np.empty((2 * size, 2))
                    grown[:size] = heap
                    heap = grown
                size = _push(heap, size, ng + octile(abs(ty - my), abs(tx - mx)) * _TIE, m)
    return False, np.inf, expanded, heap


@numba.njit(cache=True)
def _cells(cell, t):
    """(K, 2) [iy, ix] cells of the unpadded grid from the start to ``t``, every cell of the
    straight or diagonal segments between consecutive jump points."""
    count = 1
    node = t
    while cell[node].parent != -1:
        p = cell[node].parent
        count += max(abs(cell[node].y - cell[p].y), abs(cell[node].x - cell[p].x))
        node = p
    out = np.empty((count, 2), dtype=np.int64)
    i = count - 1
    node = t
    y = cell[node].y
    x = cell[node].x
    out[i, 0] = y - 1
    out[i, 1] = x - 1
    while cell[node].parent != -1:
        p = cell[node].parent
        py = cell[p].y
        px = cell[p].x
        sy = (py > y) - (py < y)
        sx = (px > x) - (px < x)
        while y != py or x != px:
            y += sy
            x += sx
            i -= 1
            out[i, 0] = y - 1
            out[i, 1] = x - 1
        node = p
    return out


def stop_flags(padded: np.ndarray) -> np.ndarray:
    """(ny + 2, nx + 2) uint8 flags of the padded grid ``padded`` (bool, True = free) where a
    straight move stops: ``BLOCKED``, and per direction of the move (``EAST``: +x, ``WEST``,
    ``SOUTH``: +y, ``NORTH``) a forced neighbour, a free side cell whose cell behind it (against
    the move) is blocked."""
    p = padded
    out = (~p).astype(np.uint8)  # BLOCKED
    c = np.s_[1:-1, 1:-1]  # the interior; "up" is the row before (y - 1), "left" the column before
    up, down, left, right = p[:-2, 1:-1], p[2:, 1:-1], p[1:-1, :-2], p[1:-1, 2:]
    up_l, up_r, down_l, down_r = p[:-2, :-2], p[:-2, 2:], p[2:, :-2], p[2:, 2:]
    east = (up & ~up_l) | (down & ~down_l)
    west = (up & ~up_r) | (down & ~down_r)
    south = (left & ~up_l) | (right & ~up_r)
    north = (left & ~down_l) | (right & ~down_r)
    out[c] |= east * np.uint8(EAST) | west * np.uint8(WEST) | south * np.uint8(SOUTH) | north * np.uint8(NORTH)
    return out


class JumpPointGrid:
    """A map prepared for jump point search: ``free`` (ny, nx) bool, padded with a blocked border."""

    def __init__(self, free: np.ndarray):
        free = np.asarray(free, dtype=bool)
        if free.ndim != 2:
            raise ValueError(f"free must be a 2-D grid, got shape {free.shape}")
        self.shape = free.shape
        self.nxp = free.shape[1] + 2
        padded = np.zeros((free.shape[0] + 2, self.nxp), dtype=bool)
        padded[1:-1, 1:-1] = free
        self.stops = stop_flags(padded).ravel()
        n = self.stops.shape[0]
        self.cell = np.zeros(n, dtype=CELL)
        self.cell["y"], self.cell["x"] = np.divmod(np.arange(n, dtype=np.int32), self.nxp)
        self.gen = 0
        self.heap = np.empty((1024, 2))

    def search(self, start, goal, resolution: float) -> tuple[np.ndarray, float, int]:
        """Optimal 8-connected path without corner cutting between cells ``start`` and ``goal``
        ([iy, ix]) where every free cell costs 1.

        Returns
        -------
        cells : (K, 2) int64 path from start to goal, every cell ([0, 2] when unreachable)
        length : float, path length in m (inf when unreachable)
        expanded : int, number of expanded jump points
        """
        s = (int(start[0]) + 1) * self.nxp + int(start[1]) + 1
        t = (int(goal[0]) + 1) * self.nxp + int(goal[1]) + 1
        if self.stops[s] & BLOCKED or self.stops[t] & BLOCKED:
            return np.zeros((0, 2), dtype=np.int64), np.inf, 0
        if self.gen >= 2**31 - 4:  # the stamp would overflow: start the stamps again
            self.cell["state"][:] = 0
            self.gen = 0
        self.gen += 2
        found, length, expanded, self.heap = _search(self.stops, self.nxp, s, t, self.cell, self.gen, self.heap)
        if not found:
            return np.zeros((0, 2), dtype=np.int64), np.inf, expanded
        return _cells(self.cell, t), length * resolution, expanded


def jump_point_grid(free: np.ndarray, start, goal, resolution: float) -> tuple[np.ndarray, float, int]:
    """One search on a map prepared for it alone (:meth:`JumpPointGrid.search`)."""
    return JumpPointGrid(free).search(start, goal, resolution)
