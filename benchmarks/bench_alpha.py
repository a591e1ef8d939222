"""Alpha-shape triangulation on branch surfaces: the joggled points against Qhull's merged facets.

Run as ``python benchmarks/bench_alpha.py [--quick]``; writes ``benchmarks/results/alpha.md``.
The inputs are the surfaces the SEM chain triangulates: the marching-cubes meshes of the truth
branches (at least 5 cells) of a synthetic stack (64 um at 0.25 um; ``--quick`` 40 um), whose
vertices lie on a half-voxel lattice. Both routes run in this process on the same vertices:
``tangle.geometry.alpha_shape`` (points joggled by ``JOGGLE`` of their extent before Qhull) and
scipy's ``Delaunay`` of the unmoved points with its default options (Qhull merges the cospherical
facets), the alpha volume then taken the same way. Times are process CPU seconds, best of 3; the
whole branch geometry (surface, hull, alpha volume) is timed with either triangulation.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
from scipy import ndimage
from scipy.spatial import Delaunay
from timing import time_best

from tangle.geometry import alpha as alpha_module
from tangle.sem import BranchGeometryParams, SyntheticParams, generate, surface
from tangle.sem.branches import _geometry

RESULTS = Path(__file__).parent / "results" / "alpha.md"


def load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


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


def merged_volume(points: np.ndarray, alpha: float) -> float:
    """The alpha volume from Qhull's triangulation of the unmoved points (scipy's defaults)."""
    d = Delaunay(points)
    p = points[d.simplices[alpha_module._circumradii(points, d.simplices) <= alpha]]
    return float(np.abs(np.linalg.det(p[:, 1:] - p[:, :1])).sum() / 6.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="a 40 um stack instead of 64 um")
    args = ap.parse_args()
    before = load()
    params = BranchGeometryParams()
    branches, voxel = truth_branches(40.0 if args.quick else 64.0)
    verts = [np.asarray(surface(m, voxel, params.remesh_um, o).vertices) for _, _, m, o in branches]
    alpha = params.alpha_um
    t_joggled, v_joggled = best_cpu(lambda: [alpha_module.alpha_shape(v, alpha).volume for v in verts])
    t_merged, v_merged = best_cpu(lambda: [merged_volume(v, alpha) for v in verts])
    diff = max(abs(a / b - 1.0) for a, b in zip(v_joggled, v_merged, strict=True))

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
        f"after {load()} (2 cores).",
        "",
        "| what | Qhull, merged facets (scipy defaults) | joggled by 1e-7 of the extent | ratio |",
        "| --- | --- | --- | --- |",
        f"| alpha volumes (triangulation + radii + volume) | {t_merged:.2f} s | {t_joggled:.2f} s | "
        f"{t_merged / t_joggled:.2f}x |",
        f"| whole branch geometry (surface, hull, alpha volume) | {g_merged:.2f} s | {g_joggled:.2f} s | "
        f"{g_merged / g_joggled:.2f}x |",
        "",
        f"Largest relative difference of a branch's alpha volume between the two: {diff:.1e}.",
        "",
    ]
    RESULTS.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
