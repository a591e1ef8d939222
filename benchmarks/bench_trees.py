"""Benchmark of the tree experiments: engine (voxel overlap volumes) against the same algorithm
with exact mesh overlap volumes (manifold3d boolean intersection of the two trees' ball unions).

Run: ``python benchmarks/bench_trees.py``. Prints a table and writes benchmarks/results/trees.md.
Measured in one process, side by side, on a small subset of phase-map instances
(Lambda = 4, theta = 90 deg, B = 4 and 5); plus the cost of one push-and-jiggle pair (25 x 25)
and, from a finished workflow run (``--results DIR``), the per-job wall times of Figure 3.
"""

from __future__ import annotations

import argparse
import glob
import os
import time
from dataclasses import replace
from pathlib import Path

import manifold3d as m3
import numpy as np
import pandas as pd

from tangle.geometry.field import StaticField
from tangle.trees.bodies import tree_body
from tangle.trees.entanglement import DragParams, drag_curve, separation_distance
from tangle.trees.growth import GrowthParams, Tree
from tangle.trees.pairs import phase_pair
from tangle.trees.push import PushParams, apart_trajectories

SEED = 20240611
SPHERE_SEGMENTS = 24


def ball_union(tree: Tree, shift=(0.0, 0.0, 0.0)) -> m3.Manifold:
    r = tree.params.diameter_units / 2
    balls = [m3.Manifold.sphere(r, SPHERE_SEGMENTS).translate(tuple(c + np.asarray(shift)))
             for c in tree.centreline]
    return m3.Manifold.batch_boolean(balls, m3.OpType.Add)


def engine_instance(first: Tree, second: Tree, drag: DragParams, thr: float):
    t0 = time.perf_counter()
    field = StaticField([tree_body(first, drag.voxel_units, drag.supersample).solid])
    d, v = drag_curve(field, first, second, drag, thr)
    return time.perf_counter() - t0, float((v - v[0]).max()), len(d)


def manifold_instance(first: Tree, second: Tree, drag: DragParams, thr: float):
    """The same drag test (same steps, same stop rule) with manifold3d intersection volumes."""
    t0 = time.perf_counter()
    a = ball_union(first)
    b = ball_union(second)
    axis = second.centre_of_mass() - first.centre_of_mass()
    axis /= np.linalg.norm(axis)
    stop = separation_distance(first, second, axis)
    vols, s = [], 0.0
    while True:
        vols.append((a ^ b.translate(tuple(s * axis))).volume())
        if s > stop or (drag.stop_when_entangled and vols[-1] - vols[0] > thr):
            break
        s += drag.step_units
    v = np.array(vols)
    return time.perf_counter() - t0, float((v - v[0]).max()), len(v)


def drag_subset(n_replicates: int):
    drag = DragParams()
    rows = []
    base = replace(GrowthParams(), branching_angle_deg=90.0)
    for b in (4, 5):
        for r in range(n_replicates):
            p = replace(base, n_branchings=b)
            first, second = phase_pair(p, SEED, r)
            te, ve, ne = engine_instance(first, second, drag, p.threshold_volume)
            tm, vm, nm = manifold_instance(first, second, drag, p.threshold_volume)
            rows.append(dict(B=b, replicate=r, engine_s=te, manifold_s=tm, ratio=tm / te,
                             engine_peak_rise=ve, manifold_peak_rise=vm, engine_steps=ne,
                             manifold_steps=nm, same_verdict=(ve > p.threshold_volume)
                             == (vm > p.threshold_volume)))
    return pd.DataFrame(rows)


def push_pair_cost(n_pairs: int) -> float:
    apart_trajectories(GrowthParams(), PushParams(), SEED, 0, 1, 1, 1)  # compile
    t0 = time.perf_counter()
    apart_trajectories(GrowthParams(), PushParams(), SEED, 0, n_pairs, 25, 25)
    return (time.perf_counter() - t0) / n_pairs


def workflow_times(results: Path) -> pd.DataFrame:
    rows = []
    for f in glob.glob(str(results / "benchmarks" / "*.tsv")):
        name = Path(f).stem
        rule = next((r for r in ("trees_phase", "trees_push", "trees_control", "trees_nearby",
                                 "trees_renders", "trees_tables", "trees_accuracy")
                     if name.startswith(r)), name)
        s = float(pd.read_csv(f, sep="\t")["s"].iloc[-1])
        rows.append(dict(rule=rule, job=name, wall_s=s))
    return pd.DataFrame(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--replicates", type=int, default=3)
    ap.add_argument("--results", type=Path, default=None,
                    help="a finished workflow run folder's results/ to sum Figure 3 job times")
    args = ap.parse_args()
    warm = phase_pair(replace(GrowthParams(), n_branchings=3), SEED, 99)
    engine_instance(*warm, DragParams(), 1e9)  # compile the kernels outside the timings
    sub = drag_subset(args.replicates)
    pair_s = push_pair_cost(2)
    lines = ["# Tree experiments: speed", "",
             f"Machine: {os.cpu_count()} cores; one process, side by side.", "",
             "## Entanglement drag test: engine vs exact mesh overlap (manifold3d)", "",
             f"Subset: Lambda = 4, theta = 90 deg, B = 4, 5, replicates 0..{args.replicates - 1}; "
             f"drag step 2 units, stop rule as in the workflow; manifold3d on unions of balls "
             f"({SPHERE_SEGMENTS} segments per circle) of the same centrelines.", "",
             sub.to_markdown(index=False, floatfmt=".4g"), "",
             f"Median time per instance: engine {sub['engine_s'].median():.3g} s, manifold3d "
             f"{sub['manifold_s'].median():.3g} s; ratio (manifold3d / engine) median "
             f"{sub['ratio'].median():.3g}, total "
             f"{sub['manifold_s'].sum() / sub['engine_s'].sum():.3g}. "
             f"Same verdict in {int(sub['same_verdict'].sum())} of {len(sub)}.", "",
             "## Push and jiggle", "",
             f"One pair (Lambda = 4, theta = 45 deg, B = 4), 25 cycles x 25 kicks, engine: "
             f"{pair_s:.3g} s per pair.", ""]
    if args.results is not None:
        wt = workflow_times(args.results)
        per = wt.groupby("rule")["wall_s"].agg(["count", "sum", "mean"]).reset_index()
        lines += ["## Workflow jobs (from a finished run)", "", per.to_markdown(index=False,
                  floatfmt=".4g"), "", f"Sum of job wall times: {wt['wall_s'].sum():.4g} s.", ""]
    text = "\n".join(lines)
    print(text)
    out = Path(__file__).parent / "results" / "trees.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text(text)


if __name__ == "__main__":
    main()
