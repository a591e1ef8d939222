"""numba kernels for hyphal-tip growth: a point hash of an obstacle and the tip-growth loop.

All lengths are in simulation units (one growth step = 1 unit). Arrays are flat float64/int64.
Random numbers come from a splitmix64 stream seeded by one uint64 drawn from ``tangle.rng``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

RULE_DEFLECT90 = 0
RULE_DIE = 1
RULE_DEFLECT45 = 2

@njit(cache=True)
def _splitmix_next(state):
    """Advance the splitmix64 state (1-element uint64 array) and return a uniform in [0, 1)."""
    state[0] = state[0] + np.uint64(0x9E3779B97F4A7C15)
    z = state[0]
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True)
def build_point_hash(points, cell_units):
    """Bucket ``points`` (n, 3) into a uniform grid of cubic cells of side ``cell_units``.

    Returns (origin (3,), dims (3,) int64, cell_start (ncell + 1,) int64, order (n,) int64): the
    points of cell c are ``points[order[cell_start[c]:cell_start[c + 1]]]``.
    """
    n = points.shape[0]
    origin = np.empty(3)
    dims = np.empty(3, dtype=np.int64)
    for k in range(3):
        lo = points[0, k]
        hi = points[0, k]
        for i in range(n):
            v = points[i, k]
            if v < lo:
                lo = v
            if v > hi:
                hi = v
        origin[k] = lo
        dims[k] = int(np.floor((hi - lo) / cell_units)) + 1
    ncell = dims[0] * dims[1] * dims[2]
    cell_of = np.empty(n, dtype=np.int64)
    counts = np.zeros(ncell + 1, dtype=np.int64)
    for i in range(n):
        ix = int((points[i, 0] - origin[0]) / cell_units)
        iy = int((points[i, 1] - origin[1]) / cell_units)
        iz = int((points[i, 2] - origin[2]) / cell_units)
        c = (ix * dims[1] + iy) * dims[2] + iz
        cell_of[i] = c
        counts[c + 1] += 1
    for c in range(ncell):
        counts[c + 1] += counts[c]
    fill = counts[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1
    return origin, dims, counts, order


@njit(cache=True)
def point_hits(p0, p1, p2, points, origin, dims, cell_start, order, cell_units, contact_units):
    """True when some point of the hashed set lies closer than ``contact_units`` to (p0, p1, p2).

    Requires ``contact_units <= cell_units`` (the 27 neighbouring cells are searched).
    """
    if points.shape[0] == 0:
        return False
    q = (p0, p1, p2)
    c3 = np.empty(3, dtype=np.int64)
    for k in range(3):
        f = (q[k] - origin[k]) / cell_units
        if f < -1.0 or f >= dims[k] + 1.0:
            return False
        c3[k] = int(np.floor(f))
    r2 = contact_units * contact_units
    for ix in range(max(c3[0] - 1, 0), min(c3[0] + 2, dims[0])):
        for iy in range(max(c3[1] - 1, 0), min(c3[1] + 2, dims[1])):
            for iz in range(max(c3[2] - 1, 0), min(c3[2] + 2, dims[2])):
                c = (ix * dims[1] + iy) * dims[2] + iz
                for j in range(cell_start[c], cell_start[c + 1]):
                    i = order[j]
                    dx = points[i, 0] - p0
                    dy = points[i, 1] - p1
                    dz = points[i, 2] - p2
                    if dx * dx + dy * dy + dz * dz < r2:
                        return True
    return False


@njit(cache=True)
def _orthonormal_pair(u0, u1, u2):
    """Two unit vectors orthogonal to the unit vector u and to each other (a fixed choice)."""
    if abs(u0) < 0.9:
        a0, a1, a2 = 1.0, 0.0, 0.0
    else:
        a0, a1, a2 = 0.0, 1.0, 0.0
    dot = a0 * u0 + a1 * u1 + a2 * u2
    e0 = a0 - dot * u0
    e1 = a1 - dot * u1
    e2 = a2 - dot * u2
    nrm = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    e0 /= nrm
    e1 /= nrm
    e2 /= nrm
    f0 = u1 * e2 - u2 * e1
    f1 = u2 * e0 - u0 * e2
    f2 = u0 * e1 - u1 * e0
    return e0, e1, e2, f0, f1, f2


@njit(cache=True)
def _tilt(u0, u1, u2, cos_a, sin_a, phi):
    """The unit vector at angle a from u, at azimuth phi about u."""
    e0, e1, e2, f0, f1, f2 = _orthonormal_pair(u0, u1, u2)
    c = np.cos(phi)
    s = np.sin(phi)
    w0 = c * e0 + s * f0
    w1 = c * e1 + s * f1
    w2 = c * e2 + s * f2
    v0 = cos_a * u0 + sin_a * w0
    v1 = cos_a * u1 + sin_a * w1
    v2 = cos_a * u2 + sin_a * w2
    nrm = np.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    return v0 / nrm, v1 / nrm, v2 / nrm


@njit(cache=True)
def grow_kernel(
    seed_xyz,
    segment_steps,
    half_angle_rad,
    n_branchings,
    retreat_units,
    rule,
    max_tips,
    obstacle,
    origin,
    dims,
    cell_start,
    order,
    cell_units,
    contact_units,
    rng_seed,
    capacity,
):
    """Grow one tree from six tips at ``seed_xyz`` along the cardinal axes.

    Every time step each live tip proposes to advance 1 unit along its direction. A proposal
    closer than ``contact_units`` to an obstacle point is rejected: the tip moves to the proposal
    minus ``retreat_units`` along its direction and turns (rule 0: random direction orthogonal to
    the last; rule 2: 45 degrees off the last at random azimuth) or dies (rule 1); nothing is
    deposited. An accepted proposal is deposited. Each tip splits every ``segment_steps`` steps
    into two tips at ``half_angle_rad`` either side of its axis in a plane of uniformly random
    azimuth, ``n_branchings`` times; growth ends one segment after the last split. When
    ``max_tips > 0`` and a split leaves more live tips than that, random tips are pruned down to
    ``max_tips``.

    Returns (positions (n, 3), directions (n, 3), generation (n,), n_rejected, n_died): the
    deposited tip positions in order of deposition, the tip direction there and the number of
    splits behind it.
    """
    state = np.empty(1, dtype=np.uint64)
    state[0] = np.uint64(rng_seed)
    max_live = 6 * 2**n_branchings
    if max_tips > 0 and 2 * max_tips < max_live:
        max_live = 2 * max_tips
    tip_p = np.empty((max_live, 3))
    tip_u = np.zeros((max_live, 3))
    tip_g = np.zeros(max_live, dtype=np.int64)
    n_live = 6
    for t in range(6):
        tip_p[t, 0] = seed_xyz[0]
        tip_p[t, 1] = seed_xyz[1]
        tip_p[t, 2] = seed_xyz[2]
        tip_u[t, t // 2] = 1.0 if t % 2 == 0 else -1.0
    out_p = np.empty((capacity, 3))
    out_u = np.empty((capacity, 3))
    out_g = np.empty(capacity, dtype=np.int64)
    n_out = 0
    n_rejected = 0
    n_died = 0
    cos_h = np.cos(half_angle_rad)
    sin_h = np.sin(half_angle_rad)
    c45 = np.cos(np.pi / 4.0)
    total_steps = (n_branchings + 1) * segment_steps
    for step in range(1, total_steps + 1):
        t = 0
        while t < n_live:
            q0 = tip_p[t, 0] + tip_u[t, 0]
            q1 = tip_p[t, 1] + tip_u[t, 1]
            q2 = tip_p[t, 2] + tip_u[t, 2]
            if point_hits(q0, q1, q2, obstacle, origin, dims, cell_start, order,
                          cell_units, contact_units):
                n_rejected += 1
                if rule == RULE_DIE:
                    n_died += 1
                    n_live -= 1
                    tip_p[t] = tip_p[n_live]
                    tip_u[t] = tip_u[n_live]
                    tip_g[t] = tip_g[n_live]
                    continue
                tip_p[t, 0] = q0 - retreat_units * tip_u[t, 0]
                tip_p[t, 1] = q1 - retreat_units * tip_u[t, 1]
                tip_p[t, 2] = q2 - retreat_units * tip_u[t, 2]
                phi = 2.0 * np.pi * _splitmix_next(state)
                if rule == RULE_DEFLECT45:
                    v0, v1, v2 = _tilt(tip_u[t, 0], tip_u[t, 1], tip_u[t, 2], c45, c45, phi)
                else:
                    v0, v1, v2 = _tilt(tip_u[t, 0], tip_u[t, 1], tip_u[t, 2], 0.0, 1.0, phi)
                tip_u[t, 0] = v0
                tip_u[t, 1] = v1
                tip_u[t, 2] = v2
            else:
                tip_p[t, 0] = q0
                tip_p[t, 1] = q1
                tip_p[t, 2] = q2
                if n_out < capacity:
                    out_p[n_out, 0] = q0
                    out_p[n_out, 1] = q1
                    out_p[n_out, 2] = q2
                    out_u[n_out, 0] = tip_u[t, 0]
                    out_u[n_out, 1] = tip_u[t, 1]
                    out_u[n_out, 2] = tip_u[t, 2]
                    out_g[n_out] = tip_g[t]
                n_out += 1
            t += 1
        if step % segment_steps == 0 and step < total_steps:
            n_old = n_live
            for t in range(n_old):
                phi = 2.0 * np.pi * _splitmix_next(state)
                u0 = tip_u[t, 0]
                u1 = tip_u[t, 1]
                u2 = tip_u[t, 2]
                a0, a1, a2 = _tilt(u0, u1, u2, cos_h, sin_h, phi)
                b0, b1, b2 = _tilt(u0, u1, u2, cos_h, sin_h, phi + np.pi)
                tip_u[t, 0] = a0
                tip_u[t, 1] = a1
                tip_u[t, 2] = a2
                tip_g[t] += 1
                tip_p[n_live] = tip_p[t]
                tip_u[n_live, 0] = b0
                tip_u[n_live, 1] = b1
                tip_u[n_live, 2] = b2
                tip_g[n_live] = tip_g[t]
                n_live += 1
            if max_tips > 0:
                while n_live > max_tips:
                    k = int(_splitmix_next(state) * n_live)
                    n_live -= 1
                    tip_p[k] = tip_p[n_live]
                    tip_u[k] = tip_u[n_live]
                    tip_g[k] = tip_g[n_live]
    if n_out > capacity:
        raise ValueError("grow_kernel: capacity exceeded")
    return out_p[:n_out], out_u[:n_out], out_g[:n_out], n_rejected, n_died
