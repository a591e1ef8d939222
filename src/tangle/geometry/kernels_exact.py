"""numba kernel of the line-integral reference for overlaps of unions of ellipsoids.

Along a line parallel to z every ellipsoid covers one exact interval (a quadratic's roots); the
union of a body's intervals and the intersection of two bodies' unions are exact, so the only
approximation of the overlap volume is the midpoint rule over the (x, y) grid of lines.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _union_intervals(x, y, centres, forms, lo, hi):
    """Sorted, merged z-intervals of a union of ellipsoids on the line (x, y); returns count."""
    n = 0
    for e in range(centres.shape[0]):
        c = centres[e]
        m = forms[e]
        dx = x - c[0]
        dy = y - c[1]
        qa = m[2, 2]
        qb = 2.0 * (m[0, 2] * dx + m[1, 2] * dy)
        qc = m[0, 0] * dx * dx + 2.0 * m[0, 1] * dx * dy + m[1, 1] * dy * dy - 1.0
        disc = qb * qb - 4.0 * qa * qc
        if disc <= 0.0:
            continue
        r = np.sqrt(disc)
        lo[n] = c[2] + (-qb - r) / (2.0 * qa)
        hi[n] = c[2] + (-qb + r) / (2.0 * qa)
        n += 1
    if n == 0:
        return 0
    order = np.argsort(lo[:n])
    slo = lo[:n][order].copy()
    shi = hi[:n][order].copy()
    m_ = 0
    lo[0] = slo[0]
    hi[0] = shi[0]
    for k in range(1, n):
        if slo[k] <= hi[m_]:
            if shi[k] > hi[m_]:
                hi[m_] = shi[k]
        else:
            m_ += 1
            lo[m_] = slo[k]
            hi[m_] = shi[k]
    return m_ + 1


@njit(cache=True)
def union_overlap_lines(ca, fa, cb, fb, x0, y0, h, nx, ny):
    """Sum over the nx * ny lines (x0 + (i + 1/2) h, y0 + (j + 1/2) h) of h^2 x overlap length."""
    la = np.empty(ca.shape[0])
    ha = np.empty(ca.shape[0])
    lb = np.empty(cb.shape[0])
    hb = np.empty(cb.shape[0])
    total = 0.0
    for i in range(nx):
        x = x0 + (i + 0.5) * h
        for j in range(ny):
            y = y0 + (j + 0.5) * h
            na = _union_intervals(x, y, ca, fa, la, ha)
            if na == 0:
                continue
            nb = _union_intervals(x, y, cb, fb, lb, hb)
            p = 0
            q = 0
            while p < na and q < nb:
                a = max(la[p], lb[q])
                b = min(ha[p], hb[q])
                if b > a:
                    total += b - a
                if ha[p] < hb[q]:
                    p += 1
                else:
                    q += 1
    return total * h * h
