"""Alpha-shape triangulation on branch surfaces: the joggled points against Qhull's merged facets.

Run as ``python benchmarks/bench_alpha.py [--quick]``; writes ``benchmarks/results/alpha.md``.
The inputs are the surfaces the SEM chain triangulates: the marching-cubes meshes of the truth
branches (at least 5 cells) of a synthetic stack (64 um at 0.25 um; ``--quick`` 40 um), whose
vertices lie on a half-voxel lattice. Both routes run in this process on the same vertices:
``tangle.geometry.alpha_shape`` (points joggled by ``JOGGLE`` of their extent before Qhull) and
scipy's ``Delaunay`` of the unmoved points, once with its default options (Qhull merges the
cospherical facets) and once with Qhull's own remedy for them, its joggle 'QJ' (as the Qhull manual
recommends for cospherical input); the alpha volume is then taken the same way from every
triangulation. Times are process CPU seconds, best of 3; the whole branch geometry (surface, hull,
alpha volume) is timed with our joggle and with the merged triangulation.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from scipy import ndimage
from scipy.spatial import Delaunay
from timing import load_average, time_best

from tangle.geometry import alpha as alpha_module
from tangle.sem import BranchGeometryParams, SyntheticParams, generate, surface
from tangle.sem.branches import _geometry

RESULTS = Path(__file__).parent / "results" / "alpha.md"


def truth_branches(side_um: float):
    """(branch, cells, mask crop, origin um) of every truth branch with >= 5 cells, and the voxel."""
    stack = generate(SyntheticParams(side_um=side_um), seed=2, replicate=0)
    lut = np.zeros(int(stack.labels.max()) + 1, dtype=np.int64)
    lut[stack.cells["label"].to_numpy()] = stack.cells["branch"].to_numpy() + 1
    labels = lut[stack.labels]
    counts = np.bincount(stack.cells["branch"].to_numpy())
    voxel = np.asarray(stack.voxel_um)
    out = []
    for b, box in enumerate(ndimage.find_objects(labels)):
        if box is not None and counts[b] >= 5:
            origin = np.array([s.start for s in box]) * voxel
            out.append((b, int(counts[b]), labels[box] == b + 1, origin))
    return out, voxel


def best_cpu(fn) -> tuple[float, object]:
    return time_best(fn, 3, time.process_time)


def qhull_volume(points: np.ndarray, alpha: float, options: str | None = None) -> float:
    """The alpha volume from Qhull's triangulation of the unmoved points with ``options`` (None:
    scipy's defaults, merged facets)."""
    d = Delaunay(points, qhull_options=options)
    p = points[d.simplices[alpha_module._circumradii(points, d.simplices) <= alpha]]
    return float(np.abs(np.linalg.det(p[:, 1:] - p[:, :1])).sum() / 6.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="a 40 um stack instead of 64 um")
    args = ap.parse_args()
    before = load_average()
    params = BranchGeometryParams()
    branches, voxel = truth_branches(40.0 if args.quick else 64.0)
    verts = [np.asarray(surface(m, voxel, params.remesh_um, o).vertices) for _, _, m, o in branches]
    alpha = params.alpha_um
    t_joggled, v_joggled = best_cpu(lambda: [alpha_module.alpha_shape(v, alpha).volume for v in verts])
    t_merged, v_merged = best_cpu(lambda: [qhull_volume(v, alpha) for v in verts])
    t_qj, v_qj = best_cpu(lambda: [qhull_volume(v, alpha, "QJ") for v in verts])

    def largest_difference(volumes):
        return max(abs(a / b - 1.0) for a, b in zip(volumes, v_merged, strict=True))

    def geometries():
        return [_geometry(b, n, m, o, voxel, params) for b, n, m, o in branches]

    g_joggled, _ = best_cpu(geometries)
    joggle = alpha_module._joggled
    alpha_module._joggled = lambda points: points  # Qhull on the unmoved points
    try:
        g_merged, _ = best_cpu(geometries)
    finally:
        alpha_module._joggled = joggle
    lines = [
        "# Alpha shapes of branch surfaces: joggled points against Qhull's merged facets",
        "",
        f"`python benchmarks/bench_alpha.py{' --quick' if args.quick else ''}`; {len(verts)} truth branches "
        f"(>= 5 cells) of a synthetic {'40' if args.quick else '64'} um stack at 0.25 um, "
        f"{sum(len(v) for v in verts)} surface vertices in all (remesh {params.remesh_um} um, alpha "
        f"{params.alpha_um} um); CPU seconds, best of 3, one process. Load average before {before}, "
        f"after {load_average()} (2 cores).",
        "",
        "| triangulation | alpha volumes (triangulation + radii + volume) | merged / this | "
        "largest relative volume difference from merged |",
        "| --- | --- | --- | --- |",
        f"| Qhull, merged facets (scipy defaults) | {t_merged:.2f} s | 1.00x | 0 |",
        f"| Qhull's joggle 'QJ' (its default size) | {t_qj:.2f} s | {t_merged / t_qj:.2f}x | "
        f"{largest_difference(v_qj):.1e} |",
        f"| ours: joggled by 1e-7 of the extent | {t_joggled:.2f} s | {t_merged / t_joggled:.2f}x | "
        f"{largest_difference(v_joggled):.1e} |",
        "",
        f"Whole branch geometry (surface, hull, alpha volume): {g_merged:.2f} s with the merged "
        f"triangulation, {g_joggled:.2f} s with ours ({g_merged / g_joggled:.2f}x).",
        "",
    ]
    RESULTS.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
