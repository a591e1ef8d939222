"""Benchmark of the porous area (Figure 4c, 4d): kernel cost per tip-step, the generic overlap test
of Figure 3 against the clearance-map test, the whole Fig 4d grid on 2 cores, the block's threshold.

Input: the default synthetic SEM stack (64 um at 0.25 um, seed 20240611), its true cell mask; the
block is the 128-voxel (32 um) cube closest to packing 0.38. Growth: Lambda = 4, theta = 45 deg,
d = 2.75 units = 4 voxels (1 um), cap 500 random-pruned tips.

    python benchmarks/bench_porous.py [--quick] [--out benchmarks/results/porous.md]

``--quick`` (< 5 min): every other density, 6 runs per cell instead of 96, fewer tiles and a
smaller comparison subset.
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from tangle.porous import (
    DensityLevel,
    TraversalParams,
    block_threshold,
    density_order,
    paper_values,
    percolation_curve,
    select_block,
    threshold_summary,
    traversal_runs,
    traversal_summary,
)
from tangle.sem.synthetic import SyntheticParams, generate

SEED = 20240611
EDGE = 128
WIDTHS = (16, 32, 64, 128)  # 1, 2, 4, 8 branch lengths (Lambda d = 11 units = 16 voxels = 4 um)
DENSITIES = (0.0, 0.1, 0.2, 0.3, 0.38, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9)
PARAMS = TraversalParams(max_steps=8000)
BLOCK_FILE = "porous_bench_block.npy"
_BLOCK = {}


def _load(path):
    from tangle.porous import Block

    solid = np.load(path)
    _BLOCK["block"] = Block(solid, 0.25)
    _BLOCK["order"] = density_order(_BLOCK["block"])


def _job(args):
    density, width, reps, test = args
    block, order = _BLOCK["block"], _BLOCK["order"]
    t0 = time.process_time()
    runs = traversal_runs(block, PARAMS, DensityLevel("distance", density), width, SEED, reps,
                          test=test, order=order)
    runs["job_cpu_s"] = time.process_time() - t0
    return runs


def _stack():
    t0 = time.perf_counter()
    stack = generate(SyntheticParams(), SEED, 0)
    mask = stack.labels > 0
    return mask, time.perf_counter() - t0


def _grid(block_path, densities, n, block_size=48):
    jobs = [(d, w, range(s, min(s + block_size, n)), "voxels") for d in densities for w in WIDTHS
            for s in range(0, n, block_size)]
    jobs.sort(key=lambda j: -j[0] * j[1])  # the slow (dense, wide) cells first
    t0 = time.perf_counter()
    with ProcessPoolExecutor(2, initializer=_load, initargs=(block_path,)) as pool:
        tables = list(pool.map(_job, jobs))
    wall = time.perf_counter() - t0
    runs = pd.concat(tables, ignore_index=True)
    cpu = float(sum(t["job_cpu_s"].iloc[0] for t in tables))
    return runs, wall, cpu, len(jobs)


def _compare(block_path, cells, n):
    """The same runs with the clearance-map test and with Figure 3's point-hash test (in this
    process, one after the other); their traversal times must agree exactly."""
    _load(block_path)
    rows = []
    for d, w in cells:
        out = {}
        for test in ("voxels", "point_hash"):
            t0 = time.process_time()
            runs = _job((d, w, range(n), test))
            out[test] = (runs, time.process_time() - t0)
        a, b = out["voxels"][0], out["point_hash"][0]
        same = bool((a["time_steps"].to_numpy() == b["time_steps"].to_numpy()).all()
                    and (a["tip_steps"].to_numpy() == b["tip_steps"].to_numpy()).all())
        steps = int(a["tip_steps"].sum())
        rows.append(dict(density=d, width_voxels=w, runs=n, tip_steps=steps, identical=same,
                         voxels_ns=1e9 * a["cpu_s"].sum() / steps,
                         point_hash_ns=1e9 * b["cpu_s"].sum() / steps,
                         voxels_total_s=out["voxels"][1], point_hash_total_s=out["point_hash"][1]))
    table = pd.DataFrame(rows)
    table["ratio_kernel"] = table["point_hash_ns"] / table["voxels_ns"]
    table["ratio_with_setup"] = table["point_hash_total_s"] / table["voxels_total_s"]
    return table


def _md(df: pd.DataFrame, digits=3) -> str:
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in df.itertuples(index=False):
        cells = [f"{v:.{digits}g}" if isinstance(v, float) else str(v) for v in row]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default="benchmarks/results/porous.md")
    ap.add_argument("--tables", default="", help="folder to write the runs, summary and threshold CSVs to")
    args = ap.parse_args()
    n = 6 if args.quick else 96
    densities = DENSITIES[::2] if args.quick else DENSITIES
    load0 = os.getloadavg()
    mask, t_stack = _stack()
    block = select_block(mask, 0.25, EDGE)
    path = Path(args.out).with_name(BLOCK_FILE)
    np.save(path, block.solid)
    t0 = time.process_time()
    thr = block_threshold(block, PARAMS.diameter_voxels, WIDTHS)
    t_thr = time.process_time() - t0
    t0 = time.process_time()
    sizes = [32, 64] if args.quick else [32, 64, 128]
    curve = percolation_curve(mask, 0.25, sizes, PARAMS.diameter_voxels, max_tiles=4 if args.quick else 12)
    finite = threshold_summary(curve)
    t_curve = time.process_time() - t0
    cells = [(0.38, 128), (0.7, 128), (0.7, 32)] if not args.quick else [(0.38, 128), (0.7, 32)]
    compare = _compare(path, cells, 4 if args.quick else 12)
    runs, wall, cpu, n_jobs = _grid(path, densities, n)
    load1 = os.getloadavg()
    path.unlink()
    summary = traversal_summary(runs)
    rows = paper_values(dict(summary=summary, thresholds=thr, finite_size=finite))
    if args.tables:
        folder = Path(args.tables)
        folder.mkdir(parents=True, exist_ok=True)
        tables = dict(runs=runs, summary=summary, thresholds=thr, finite_size=finite)
        for name, table in tables.items():
            table.to_csv(folder / f"{name}.csv", index=False)
    per_step = 1e9 * runs["cpu_s"].sum() / runs["tip_steps"].sum()
    text = f"""# Porous benchmark ({'quick' if args.quick else 'full'})

Machine load (1, 5, 15 min) at start {tuple(round(x, 2) for x in load0)}, at end
{tuple(round(x, 2) for x in load1)} on 2 cores; CPU times are
the numbers to compare between runs, wall times are what this load gave.

Input: default synthetic stack (256^3 at 0.25 um, built in {t_stack:.1f} s); block {EDGE}^3 voxels
(32 um) at corner {block.corner_voxels}, packing found {block.packing:.4f} (target 0.38).
Growth: Lambda 4, theta 45 deg, d = 2.75 units = {PARAMS.diameter_voxels:g} voxels
({PARAMS.diameter_voxels * 0.25:g} um), cap {PARAMS.growth.max_tips} tips (random pruning),
max_steps {PARAMS.max_steps}; widths {WIDTHS} voxels = 1, 2, 4, 8 branch lengths; densities
{densities} (distance family).

## Fig 4d grid: {len(densities)} densities x {len(WIDTHS)} widths x {n} runs = {len(runs)} runs

{n_jobs} jobs of at most 48 replicates on a 2-process pool: wall {wall:.1f} s ({wall / 60:.2f} min),
CPU {cpu:.1f} s of which {cpu - runs['cpu_s'].sum():.1f} s medium setup (clearance map, candidate
lists; once per job) (target: under 15 min wall on 2 cores). Kernel cost over the grid:
{per_step:.1f} ns per tip-step ({runs['tip_steps'].sum():.3g} tip-steps; kernel CPU
{runs['cpu_s'].sum():.1f} s); {int((~runs['traversed']).sum())} censored runs.

{_md(summary[['width_voxels', 'density', 'n_censored', 'rmst_steps', 'km_median_steps',
              'reference_steps', 'normalised_rmst', 'normalised_sd']])}

## The clearance-map test against Figure 3's point-hash test (same runs, this process)

Kernel ns per tip-step (kernel CPU / tip-steps) and total CPU including the medium's setup
(clearance map and candidate lists, or the point hash) for each cell; `identical`: the two give the
same traversal times and tip-step counts.

{_md(compare)}

## The block's own threshold (d = {PARAMS.diameter_voxels:g} voxels)

By width ({t_thr:.1f} s CPU): {_md(thr[['width_voxels', 'packing', 'threshold']], 4)}

Finite-size curve over cubic tiles of the stack ({t_curve:.1f} s CPU; the inf row is the
extrapolation with nu = 0.8765): {_md(finite, 4)}

## Paper values

{_md(pd.DataFrame(rows)[['key', 'value', 'uncertainty', 'holds']], 4)}

Notes: {' | '.join(r['note'] for r in rows)}
"""
    Path(args.out).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
