"""SEM chain quality per stack appearance and per SBF-SEM artefact, beside today's chain.

Run as ``python benchmarks/bench_sem_appearance.py [--quick]``; writes
``benchmarks/results/sem_appearance.md``. For every condition (an appearance and resin polarity of
:data:`tangle.sem.render.APPEARANCE_LEVELS`, or today's look with one artefact of
:class:`tangle.sem.render.ArtefactParams` switched on) the bond model is calibrated on stacks of
that condition and the chain (appearance detected) is scored on quality stacks of it: cell AP at
IoU 0.5, adapted Rand error, bond precision and recall, branch ARI (:func:`tangle.sem.analysis.
evaluate`). "Today" is the chain before appearances: walls taken as bright on dark resin
(``appearance="bright_walls", resin="dark"``, the same code path) with the bond model calibrated on
today's default look, as the workflow calibrates. Stacks: ``--quick`` 32 um at 0.25 um (128^3),
one calibration and one quality stack per condition; default 40 um (160^3), two and three.
``--only appearances|artefacts`` runs one half of the conditions (to run the halves side by side),
``--out`` names the results file.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
from pathlib import Path

import numpy as np

from tangle.sem.branches import BranchGeometryParams
from tangle.sem.chain import ChainParams, calibrate
from tangle.sem.evaluation import evaluate
from tangle.sem.render import APPEARANCE_LEVELS, ArtefactParams, render_params
from tangle.sem.segment import SegmentParams, segment_cells
from tangle.sem.synthetic import SyntheticParams, generate

RESULTS = Path(__file__).parent / "results" / "sem_appearance.md"
SCENE = "bench-appearance"
ARTEFACTS = {
    "slice brightness jitter (gain sd 0.05, offset sd 0.03)": ArtefactParams(
        slice_gain_sd=0.05, slice_offset_sd=0.03
    ),
    "lateral drift (random walk, step sd 0.05 um/slice)": ArtefactParams(lateral_drift_um=0.05),
    "charging streaks (0.5 per slice, amplitude 0.3, 4 um)": ArtefactParams(streaks_per_slice=0.5),
    "knife marks (4 stripes, amplitude 0.1)": ArtefactParams(knife_marks=4),
    "all four artefacts": ArtefactParams(
        slice_gain_sd=0.05, slice_offset_sd=0.03, lateral_drift_um=0.05, streaks_per_slice=0.5, knife_marks=4
    ),
}
METRICS = ("ap50", "adapted_rand_error", "bond_precision", "bond_recall", "ari")
TODAY = ChainParams(SegmentParams(appearance="bright_walls", resin="dark"))
NEW = ChainParams()
GEOMETRY = BranchGeometryParams()


def conditions():
    for (walls, resin) in APPEARANCE_LEVELS:
        yield f"{walls} on {resin} resin", render_params(walls, resin)
    for name, art in ARTEFACTS.items():
        yield f"bright_walls on dark resin + {name}", render_params(artefacts=art)


def score(stacks, model, chain) -> tuple[dict, str]:
    """Mean and max-min of the metrics over the stacks, or the chain's error message."""
    rows = []
    for s in stacks:
        try:
            rows.append(evaluate(s, model, chain, GEOMETRY))
        except ValueError as err:
            return {}, f"fails: {err}"
    stats = {m: (float(np.mean([r[m] for r in rows])), float(np.min([r[m] for r in rows]))) for m in METRICS}
    return stats, ""


def detected(stack) -> str:
    """The appearance detected on a stack (the first quality stack of a condition)."""
    try:
        return segment_cells(stack.image, stack.voxel_um, NEW.segment).appearance.describe()
    except ValueError as err:
        return f"error: {err}"


def cell(values: dict, m: str) -> str:
    if m not in values:
        return "-"
    mean, low = values[m]
    return f"{mean:.3f} ({low:.3f})" if m != "adapted_rand_error" else f"{mean:.3f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", choices=("appearances", "artefacts"), help="run one half of the conditions")
    ap.add_argument("--out", type=Path, default=RESULTS)
    args = ap.parse_args()
    side, n_cal, n_q = (32.0, 1, 1) if args.quick else (40.0, 2, 3)
    base = SyntheticParams(side_um=side, voxel_um=(0.25, 0.25, 0.25))
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    today_model = calibrate([generate(base, 1, i, SCENE + "-cal") for i in range(n_cal)], TODAY)
    lines = [
        "# SEM chain quality per appearance and artefact\n",
        f"`python benchmarks/bench_sem_appearance.py{' --quick' if args.quick else ''}`: synthetic "
        f"{side:g} um blocks at 0.25 um ({int(side / 0.25)}^3 voxels), packing 0.38; per condition "
        f"{n_cal} calibration stack(s) and {n_q} quality stacks (seeds fixed). Cells: AP at IoU 0.5 "
        "and adapted Rand error; bonds: precision and recall against the intact true bonds; "
        "branches: adjusted Rand index of the partition. Entries: mean over the quality stacks "
        "(lowest in brackets); *detected*: the appearance detected on the first quality stack. "
        "**today**: walls taken as bright on dark resin, bond model "
        "calibrated on today's default look (the chain before appearances); **now**: appearance "
        "detected, bond model calibrated on stacks of the condition's look.\n",
        "| condition | detected | chain | " + " | ".join(METRICS) + " |",
        "| --- | --- | --- | " + " | ".join("---" for _ in METRICS) + " |",
    ]
    for name, render in conditions():
        is_artefact = "+" in name
        if args.only and is_artefact != (args.only == "artefacts"):
            continue
        params = dataclasses.replace(base, render=render)
        quality = [generate(params, 2, i, SCENE + "-quality") for i in range(n_q)]
        model = calibrate([generate(params, 1, i, SCENE + "-cal") for i in range(n_cal)], NEW)
        seen = detected(quality[0]).replace(" (detected)", "")
        for label, chain, m in (("today", TODAY, today_model), ("now", NEW, model)):
            values, note = score(quality, m, chain)
            row = " | ".join(cell(values, k) for k in METRICS) if values else note + " |" * (len(METRICS) - 1)
            lines.append(f"| {name} | {seen if label == 'now' else ''} | {label} | {row} |")
            print(lines[-1], flush=True)
    load1 = os.getloadavg()
    lines.append(
        f"\nWall time {time.perf_counter() - t0:.0f} s on one core; load average (1, 5, 15 min) at "
        f"start {tuple(round(x, 2) for x in load0)}, at end {tuple(round(x, 2) for x in load1)} "
        f"({os.cpu_count()}-core machine).\n"
    )
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
