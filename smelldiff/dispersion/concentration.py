"""Concentration from live filaments with GADEN's kernel and obstacle occlusion.

ppm(x) = sum_f C_f exp(-|x - x_f|^2 / (2 sigma_f^2)), C_f = ppm_centre (sigma0 / sigma_f)^3, counting a
filament only within ``cutoff`` sigma_f of x and only when the straight line from the filament
to x crosses no obstacle cell (marched at half-cell steps), so gas never leaks through a box or
a wall. Point queries gather over filaments; grid queries scatter each filament into the cells
within its cut-off (the fast path for time averages), and skip the march for a row of cells
whose lines of sight all lie in a box of cells that holds no obstacle (prefix sums of the
obstacle cells answer that in constant time; the result is the march's, exactly).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from smelldiff.dispersion.domain import OBSTACLE

CUTOFF = 3.0  # sigma
BOX_PAD = 1e-9  # m, far above rounding, far below a cell


@numba.njit(cache=True)
def _visible(kind, res, ax, ay, az, bx, by, bz):
    dist = math.sqrt((bx - ax) ** 2 + (by - ay) ** 2 + (bz - az) ** 2)
    n = int(math.ceil(dist / (0.5 * res)))
    nz, ny, nx = kind.shape
    for s in range(1, n + 1):
        a = s / n
        ix = int(math.floor((ax + a * (bx - ax)) / res))
        iy = int(math.floor((ay + a * (by - ay)) / res))
        iz = int(math.floor((az + a * (bz - az)) / res))
        if ix < 0 or iy < 0 or iz < 0 or ix >= nx or iy >= ny or iz >= nz or kind[iz, iy, ix] == OBSTACLE:
            return False
    return True


@numba.njit(cache=True)
def _ppm_at(points, pos, sigma, centre, kind, res, cutoff):
    out = np.zeros(points.shape[0])
    for p in range(points.shape[0]):
        px, py, pz = points[p, 0], points[p, 1], points[p, 2]
        total = 0.0
        for f in range(pos.shape[0]):
            s = sigma[f]
            dx, dy, dz = px - pos[f, 0], py - pos[f, 1], pz - pos[f, 2]
            r2 = dx * dx + dy * dy + dz * dz
            if r2 > (cutoff * s) ** 2:
                continue
            if _visible(kind, res, pos[f, 0], pos[f, 1], pos[f, 2], px, py, pz):
                total += centre[f] * math.exp(-0.5 * r2 / (s * s))
        out[p] = total
    return out


@numba.njit(cache=True)
def obstacle_sums(kind):
    """(nz + 1, ny + 1, nx + 1) int32: obstacle cells in kind[:iz, :iy, :ix] at [iz, iy, ix]."""
    nz, ny, nx = kind.shape
    s = np.zeros((nz + 1, ny + 1, nx + 1), np.int32)
    for iz in range(nz):
        for iy in range(ny):
            for ix in range(nx):
                s[iz + 1, iy + 1, ix + 1] = ((kind[iz, iy, ix] == OBSTACLE) + s[iz, iy + 1, ix + 1]
                                             + s[iz + 1, iy, ix + 1] + s[iz + 1, iy + 1, ix] - s[iz, iy, ix + 1]
                                             - s[iz, iy + 1, ix] - s[iz + 1, iy, ix] + s[iz, iy, ix])
    return s


@numba.njit(cache=True)
def _clear_box(sums, res, x0, x1, y0, y1, z0, z1):
    """True when every cell met by points in [x0, x1] x [y0, y1] x [z0, z1] m is in range and free.
    The box is widened by BOX_PAD m: a marched point may round an ulp past a segment's end (onto a
    cell face, such as the plane z = 0.5 m)."""
    nz, ny, nx = sums.shape[0] - 1, sums.shape[1] - 1, sums.shape[2] - 1
    i0, i1 = int(math.floor((x0 - BOX_PAD) / res)), int(math.floor((x1 + BOX_PAD) / res))
    j0, j1 = int(math.floor((y0 - BOX_PAD) / res)), int(math.floor((y1 + BOX_PAD) / res))
    k0, k1 = int(math.floor((z0 - BOX_PAD) / res)), int(math.floor((z1 + BOX_PAD) / res))
    if i0 < 0 or j0 < 0 or k0 < 0 or i1 >= nx or j1 >= ny or k1 >= nz:
        return False
    count = (sums[k1 + 1, j1 + 1, i1 + 1] - sums[k0, j1 + 1, i1 + 1] - sums[k1 + 1, j0, i1 + 1]
             - sums[k1 + 1, j1 + 1, i0] + sums[k0, j0, i1 + 1] + sums[k0, j1 + 1, i0] + sums[k1 + 1, j0, i0]
             - sums[k0, j0, i0])
    return count == 0


@numba.njit(cache=True)
def _deposit_plane(out, z, pos, sigma, centre, kind, sums, res, cutoff):
    ny, nx = out.shape
    for f in range(pos.shape[0]):
        s = sigma[f]
        fx, fy, fz = pos[f, 0], pos[f, 1], pos[f, 2]
        dz = z - fz
        reach2 = (cutoff * s) ** 2 - dz * dz
        if reach2 <= 0:
            continue
        reach = math.sqrt(reach2)
        ix0 = max(0, int(math.floor((fx - reach) / res)))
        ix1 = min(nx - 1, int(math.floor((fx + reach) / res)))
        iy0 = max(0, int(math.floor((fy - reach) / res)))
        iy1 = min(ny - 1, int(math.floor((fy + reach) / res)))
        # the segments from the filament to a row's cell centres lie in one box of cells; where it holds
        # no obstacle they are all visible (the border columns, walls in a room, are marched as ever)
        jx0, jx1 = max(ix0, 1), min(ix1, nx - 2)
        for iy in range(iy0, iy1 + 1):
            cy = (iy + 0.5) * res
            clear = jx0 <= jx1 and _clear_box(sums, res, min(fx, (jx0 + 0.5) * res), max(fx, (jx1 + 0.5) * res),
                                              min(fy, cy), max(fy, cy), min(fz, z), max(fz, z))
            for ix in range(ix0, ix1 + 1):
                cx = (ix + 0.5) * res
                r2 = (cx - fx) ** 2 + (cy - fy) ** 2 + dz * dz
                if r2 > (cutoff * s) ** 2:
                    continue
                if (clear and jx0 <= ix <= jx1) or _visible(kind, res, fx, fy, fz, cx, cy, z):
                    out[iy, ix] += centre[f] * math.exp(-0.5 * r2 / (s * s))


def concentration_at(points: np.ndarray, filaments, kind: np.ndarray, resolution: float,
                     cutoff: float = CUTOFF) -> np.ndarray:
    """ppm at world points (N, 3) from ``filaments = (pos (F, 3), sigma (F,), centre (F,))``."""
    pos, sigma, centre = filaments
    pts = np.ascontiguousarray(np.atleast_2d(points), dtype=np.float64)
    return _ppm_at(pts, np.ascontiguousarray(pos), sigma, centre, kind, float(resolution), float(cutoff))


def concentration_plane(z: float, shape: tuple[int, int], filaments, kind: np.ndarray, resolution: float,
                        cutoff: float = CUTOFF, out: np.ndarray | None = None,
                        sums: np.ndarray | None = None) -> np.ndarray:
    """ppm at the cell centres (ny, nx) of the horizontal plane at height ``z`` m (adds into ``out``).
    ``sums``: :func:`obstacle_sums` of ``kind``, passed in when planes of one domain are repeated."""
    pos, sigma, centre = filaments
    out = np.zeros(shape) if out is None else out
    sums = obstacle_sums(kind) if sums is None else sums
    _deposit_plane(out, float(z), np.ascontiguousarray(pos), sigma, centre, kind, sums, float(resolution),
                   float(cutoff))
    return out
