"""Benchmark of the tree entanglement test at matched accuracy: the engine's voxel overlap volumes
against manifold3d's boolean intersections of the two trees' ball unions, both measured against a
reference overlap of the balls (``tangle.geometry.exact``: exact intervals along z on lines
REFERENCE_SPACING apart, whose error is estimated by doubling the spacing; errors below it are
the reference's, not the method's).

Run: ``python benchmarks/bench_trees.py [--quick] [--results DIR]``; writes
benchmarks/results/trees.md. Per instance (Lambda = 4, theta = 90 deg), the engine runs the whole
drag test (setup included); the peak rise of the overlap (its value at the engine's peak step
minus its start value) is computed by the reference and by manifold3d at increasing sphere resolution
(volume-matched sphere meshes), at those two positions; manifold3d's time for a whole test is its
measured time per query times the test's query count plus its mesh setup. Times are CPU seconds
(time.process_time); the load average is recorded at start and end. ``--results`` adds the
per-rule job times of a finished workflow run.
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

from tangle.geometry.exact import ellipsoid_union_overlap_volume
from tangle.geometry.field import StaticField
from tangle.trees.bodies import tree_body
from tangle.trees.entanglement import DragParams, drag_curve
from tangle.trees.growth import GrowthParams, Tree
from tangle.trees.pairs import phase_pair
from tangle.trees.push import PushParams, apart_trajectories

SEED = 20240611
SEGMENTS = (8, 12, 16, 24, 48)
# the reference's line spacing (units; the tree diameter is 2.75): its midpoint rule converges at
# about first order in the spacing, 6e-4 relative at 0.2 and 1e-4 at 0.05 on the B = 4 instance
REFERENCE_SPACING = 0.05
VOXELS = (1.0, 0.5, 0.25, 0.125)


def load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def balls(tree: Tree, shift):
    c = tree.centreline + shift
    return c, np.full((len(c), 3), tree.params.diameter_units / 2), np.broadcast_to(
        np.eye(3), (len(c), 3, 3))


def ball_union(tree: Tree, segments: int) -> m3.Manifold:
    """Union of volume-matched sphere meshes (each scaled to the ball's volume)."""
    r = tree.params.diameter_units / 2
    unit = m3.Manifold.sphere(1.0, segments)
    k = r * (4.0 / 3.0 * np.pi / unit.volume()) ** (1.0 / 3.0)
    sphere = unit.scale([k, k, k])
    return m3.Manifold.batch_boolean([sphere.translate(tuple(c)) for c in tree.centreline],
                                     m3.OpType.Add)


def engine_test(first: Tree, second: Tree, drag: DragParams, thr: float):
    t0 = time.process_time()
    field = StaticField([tree_body(first, drag.voxel_units, drag.supersample).solid])
    d, v = drag_curve(field, first, second, drag, thr)
    return time.process_time() - t0, d, v


def instance_rows(b: int, r: int, drag: DragParams, segments, voxels):
    """Rows of one instance: the engine at the default voxel (its peak step picks the two
    positions) and at the other ``voxels``, and manifold3d at ``segments``."""
    p = replace(GrowthParams(), branching_angle_deg=90.0, n_branchings=b)
    first, second = phase_pair(p, SEED, r)
    t_engine, d, v = engine_test(first, second, drag, p.threshold_volume)
    axis = second.centre_of_mass() - first.centre_of_mass()
    axis /= np.linalg.norm(axis)
    k = int(np.argmax(v - v[0]))

    def reference_rise(spacing):
        """The reference's overlap at the peak step minus its overlap at the start."""
        start, peak = (ellipsoid_union_overlap_volume(balls(first, 0.0), balls(second, d[i] * axis), spacing)
                       for i in (0, k))
        return peak - start

    rise = reference_rise(REFERENCE_SPACING)
    reference_error = abs(reference_rise(2 * REFERENCE_SPACING) / rise - 1)  # an upper estimate
    rows = []
    for h in voxels:
        if h == drag.voxel_units:
            t_h, rise_h = t_engine, v[k] - v[0]
        else:
            t_h, dh, vh = engine_test(first, second, replace(drag, voxel_units=h),
                                      p.threshold_volume)
            rise_h = (vh[min(k, len(vh) - 1)] - vh[0]) if len(dh) > k else vh.max() - vh[0]
        rows.append(dict(B=b, replicate=r, method=f"engine h = {h}", steps=len(d),
                         cpu_s_per_test=t_h, peak_rise_rel_error=abs(rise_h / rise - 1),
                         reference_peak_rise=rise, reference_error=reference_error,
                         same_verdict=(rise_h > p.threshold_volume)
                         == (rise > p.threshold_volume)))
    for seg in segments:
        t0 = time.process_time()
        ma, mb = ball_union(first, seg), ball_union(second, seg)
        setup = time.process_time() - t0
        t0 = time.process_time()
        vm = [(ma ^ mb.translate(tuple(d[i] * axis))).volume() for i in (0, k)]
        per_query = (time.process_time() - t0) / 2
        rows.append(dict(B=b, replicate=r, method=f"manifold3d {seg} segments", steps=len(d),
                         cpu_s_per_test=setup + per_query * len(d),
                         peak_rise_rel_error=abs((vm[1] - vm[0]) / rise - 1),
                         reference_peak_rise=rise, reference_error=reference_error,
                         same_verdict=(vm[1] - vm[0] > p.threshold_volume)
                         == (rise > p.threshold_volume)))
    return rows


def push_pair_cost(n_pairs: int) -> float:
    apart_trajectories(GrowthParams(), PushParams(), SEED, 0, 1, 1, 1)  # compile
    t0 = time.process_time()
    apart_trajectories(GrowthParams(), PushParams(), SEED, 0, n_pairs, 25, 25)
    return (time.process_time() - t0) / n_pairs


def workflow_times(results: Path) -> pd.DataFrame:
    rows = []
    for f in glob.glob(str(results / "benchmarks" / "*.tsv")):
        name = Path(f).stem
        rule = next((r for r in ("trees_phase", "trees_push", "trees_control", "trees_nearby",
                                 "trees_renders", "trees_tables", "trees_accuracy")
                     if name.startswith(r)), name)
        rows.append(dict(rule=rule, job=name, wall_s=float(pd.read_csv(f, sep="\t")["s"].iloc[-1])))
    return pd.DataFrame(rows)


def matched_summary(sub: pd.DataFrame) -> str:
    """Median error and cost per method, and at matched accuracy both ways: for each engine
    setting the cheapest manifold3d resolution whose median error is at most the engine's, and
    for each manifold3d resolution the cheapest engine voxel at most as wrong."""
    med = sub.groupby("method")[["peak_rise_rel_error", "cpu_s_per_test"]].median()
    lines = [med.to_markdown(floatfmt=".3g"), ""]
    engine = med.loc[[m for m in med.index if m.startswith("engine")]]
    manifold = med.loc[[m for m in med.index if m.startswith("manifold")]]
    for own, peers, peer_name in ((engine, manifold, "manifold3d"), (manifold, engine, "engine")):
        for name, row in own.iterrows():
            ok = peers[peers["peak_rise_rel_error"] <= row["peak_rise_rel_error"]]
            if len(ok) == 0:
                lines.append(f"- {name} (error {row['peak_rise_rel_error']:.2e}): no {peer_name} "
                             "setting tried is as accurate.")
                continue
            pick = ok["cpu_s_per_test"].idxmin()
            far = ("" if peers.loc[pick, "peak_rise_rel_error"] >= 0.5 * row["peak_rise_rel_error"]
                   else f" ({peer_name} more than twice as accurate here)")
            engine_s = row["cpu_s_per_test"] if own is engine else peers.loc[pick, "cpu_s_per_test"]
            manifold_s = peers.loc[pick, "cpu_s_per_test"] if own is engine else row["cpu_s_per_test"]
            lines.append(f"- {name} (error {row['peak_rise_rel_error']:.2e}): cheapest {peer_name} "
                         f"at most as wrong is {pick} (error {peers.loc[pick, 'peak_rise_rel_error']:.2e});"
                         f" manifold3d / engine CPU time {manifold_s / engine_s:.3g}x{far}.")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one instance, four sphere "
                    "resolutions (< 5 min)")
    ap.add_argument("--replicates", type=int, default=2)
    ap.add_argument("--results", type=Path, default=None,
                    help="a finished workflow run folder's results/ to sum Figure 3 job times")
    args = ap.parse_args()
    start = load()
    drag = DragParams()
    warm = phase_pair(replace(GrowthParams(), n_branchings=3), SEED, 99)
    engine_test(*warm, drag, 1e9)  # compile the kernels outside the timings
    segs = SEGMENTS[:4] if args.quick else SEGMENTS
    reps = 1 if args.quick else args.replicates
    voxels = VOXELS
    rows = [row for b in ((4,) if args.quick else (4, 5)) for r in range(reps)
            for row in instance_rows(b, r, drag, segs, voxels)]
    sub = pd.DataFrame(rows)
    pair_s = push_pair_cost(1 if args.quick else 2)
    lines = ["# Tree experiments: speed at matched accuracy", "",
             f"Mode: {'quick' if args.quick else 'full'}; machine: {os.cpu_count()} cores; "
             f"load average (1/5/15 min) at start {start}.", "",
             "## Entanglement drag test: engine vs manifold3d, errors against the balls' overlap", "",
             f"Lambda = 4, theta = 90 deg; drag step {drag.step_units} units, engine voxel "
             f"{drag.voxel_units} units, estimator {drag.estimator}. Error: relative error of the "
             "peak rise of the overlap (the entanglement statistic), against the reference "
             f"(lines {REFERENCE_SPACING} units apart; its own error, estimated from twice the "
             f"spacing, at most {sub['reference_error'].max():.1e}).", "",
             sub.to_markdown(index=False, floatfmt=".4g"), "", matched_summary(sub), "",
             "## Push and jiggle", "",
             f"One pair (Lambda = 4, theta = 45 deg, B = 4), 25 cycles x 25 kicks, engine: "
             f"{pair_s:.3g} CPU s per pair.", ""]
    if args.results is not None:
        wt = workflow_times(args.results)
        per = wt.groupby("rule")["wall_s"].agg(["count", "sum", "mean"]).reset_index()
        lines += ["## Workflow jobs (from a finished run)", "", per.to_markdown(index=False,
                  floatfmt=".4g"), "", f"Sum of job wall times: {wt['wall_s'].sum():.4g} s.", ""]
    lines += [f"Load average at the end: {load()}.", ""]
    text = "\n".join(lines)
    print(text)
    out = Path(__file__).parent / "results" / "trees.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text(text)


if __name__ == "__main__":
    main()
