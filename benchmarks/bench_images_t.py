"""Where the Figure 5c, 5d t moves: the designed diameters, the truth, a perfect segmentation, ours.

Run as ``python benchmarks/bench_images_t.py [--quick]``; writes ``benchmarks/results/images_t.md``.
For each seed, each strain's fields are drawn from the paper's summary statistics as the workflow
draws them (``size_design``, ``condition_fields``, the default config) and the pooled t of each
comparison is taken four ways: from the designed diameters; from the truth objects' areas (the
groups placed in the fields, none cut by the edge); from the truth label image measured like a
segmentation (what a perfect segmentation of the rendered field gives, overlapping pairs and
all); and from our segmentation (``segment_clusters`` with the config's group settings). Per strain
it counts the segmented groups that match no truth group (IoU <= 0.5: fragments or merged pairs)
and the truth groups that no segmented group matches. Seeds 11-13 (``--quick``: 11), two processes.
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from tangle.images.groups import condition_fields
from tangle.images.measure import match_objects, measure_clusters
from tangle.images.presets import SIZE_CONDITIONS, size_design
from tangle.images.segment import segment_clusters
from tangle.paper import REPORTED_BY_KEY
from tangle.stats import two_sample_t
from tangle.workflow.images import ImagesConfig

RESULTS = Path(__file__).parent / "results" / "images_t.md"
COMPARISONS = (("fig5c_t", "ace2", "ace2 mac"), ("fig5d_t", "ace2 rsr1 mac", "ace2 rsr1"))
ROUTES = ("design", "truth objects", "truth labels measured", "segmented")


def strain_diameters(job) -> tuple[str, int, dict]:
    """The diameters of one strain and seed by every route, and the unmatched counts."""
    strain, seed = job
    cfg = ImagesConfig()
    design = size_design(REPORTED_BY_KEY, cfg.sizes.t_values, seed, strain, cfg.sizes.base_sizes_um)
    out = {route: [] for route in ROUTES} | {"unmatched segmented": 0, "unmatched truth": 0}
    out["design"] = list(design)
    for f in condition_fields(SIZE_CONDITIONS[strain], design, cfg.groups.imaging, seed):
        truth = f.truth[f.truth["kind"].isin(["group", "pair"]) & ~f.truth["touches_border"]]
        out["truth objects"] += list(truth["diameter_um"])
        perfect = measure_clusters(f.truth_labels, f.pixel_um)
        placed = perfect["label"].isin(truth["object"])
        out["truth labels measured"] += list(perfect.loc[placed, "diameter_um"])
        labels = segment_clusters(f.image, cfg.groups.segment, f.pixel_um)
        found = measure_clusters(labels, f.pixel_um)
        out["segmented"] += list(found["diameter_um"])
        match = match_objects(f.truth_labels, labels)
        out["unmatched segmented"] += int((~found["label"].isin(match["label"])).sum())
        out["unmatched truth"] += int((~truth["object"].isin(match["object"])).sum())
    return strain, seed, out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="seed 11 alone")
    args = ap.parse_args()
    seeds = (11,) if args.quick else (11, 12, 13)
    before, t0 = os.getloadavg(), time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        jobs = [(strain, seed) for seed in seeds for strain in SIZE_CONDITIONS]
        found = {(strain, seed): out for strain, seed, out in pool.map(strain_diameters, jobs)}
    lines = [
        "# Where the Figure 5c, 5d t moves (synthetic, paper N)",
        "",
        f"`python benchmarks/bench_images_t.py{' --quick' if args.quick else ''}`. Pooled t of each "
        "comparison from the designed diameters, the truth objects' areas, the truth label image "
        "measured like a segmentation (a perfect segmentation of the rendered field, overlapping "
        "pairs and all) and our segmentation (the default config). 'Unmatched': segmented groups "
        "matching no truth group at IoU > 0.5 (fragments, merged pairs) / truth groups no segmented "
        "group matches. The paper prints 5c's t as -33.5 and 5d's as 60.6: within rounding means "
        "within 0.05.",
        "",
        "| t | seed | " + " | ".join(ROUTES) + " | unmatched segmented / truth groups, per strain |",
        "|---|---|" + "---|" * (len(ROUTES) + 1),
    ]
    for key, first, second in COMPARISONS:
        for seed in seeds:
            a, b = found[(first, seed)], found[(second, seed)]
            t = [two_sample_t(np.asarray(a[r]), np.asarray(b[r]))["t_pooled"] for r in ROUTES]
            counts = "; ".join(
                f"{s}: {found[(s, seed)]['unmatched segmented']} / {found[(s, seed)]['unmatched truth']}"
                for s in (first, second)
            )
            lines.append(f"| {key} | {seed} | " + " | ".join(f"{v:.2f}" for v in t) + f" | {counts} |")
    after = os.getloadavg()
    lines += [
        "",
        f"Wall time {time.perf_counter() - t0:.0f} s on 2 processes; load average before "
        + " ".join(f"{x:.2f}" for x in before) + ", after " + " ".join(f"{x:.2f}" for x in after) + ".",
        "",
    ]
    RESULTS.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
