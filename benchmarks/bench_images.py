"""Image measurements: speed, an independent route, and the done-means numbers on synthetic truth.

1. One 2048 x 2048 three-channel field with ~300 clusters: segmentation + colour classes on one
   core (best of 3, generation not counted).
2. Per-cluster measurements (area, equivalent diameter, centroid, red and green pixel fractions)
   by scikit-image ``regionprops_table`` + bincount against a plain ``scipy.ndimage`` route
   (``sum_labels``, ``center_of_mass``) on the same labels: agreement (max |difference|) and time
   ratio. (cp-measure, CellProfiler's measurement library, needs pillow < 12 through centrosome,
   while the environment has pillow 13, so it does not install beside our pins.)
3. Figure 5 + S5 + 2a at the paper's N on 2 worker processes (generation and measurement timed
   apart; the target is the measurement), with the accuracy against truth: detection F1, median
   diameter error, n_e against the truth's binomial interval, bud-scar angle error, t and z.
4. The measured minus the designed t of Figure 5c, 5d and S5 over six more seeds, beside the paper's
   rounding of each t (how far measurement noise alone moves a t).

``--quick`` runs 3. at reduced N (a third of the colour clusters, a fifth of the Figure 5c, 5d
groups) and 4. on three seeds without the sizes. Writes benchmarks/results/images.md with the
machine load.
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import ndimage
from timing import time_best

from tangle.images.colour import ColourParams, classify, colour_fractions
from tangle.images.fields import ColourFieldParams, ColourScenario, colour_field
from tangle.images.measure import detection_scores, match_objects, measure_clusters
from tangle.images.segment import SegmentParams, segment_clusters
from tangle.paper import reported
from tangle.workflow.images import (
    CONDITIONS,
    SCAR_STRAINS,
    STRAINS,
    TUBES,
    ImagesConfig,
    angle_panels,
    colour_condition_tables,
    colour_panels,
    paper_rows,
    scar_tables,
    size_panels,
    strain_tables,
    tube_tables,
    vortex_panels,
)

SEED = 2026


def speed_field():
    """One 2048^2 field with ~300 clusters (all objects of a 300-cluster scenario in one field)."""
    scenario = ColourScenario("speed", 285, 0.26, 0.033)
    params = ColourFieldParams(field_px=2048, coverage=0.3)
    objects_rng = np.random.default_rng(0)
    from tangle.images.fields import _lognormal, _object_specs

    specs = _object_specs(scenario, objects_rng)
    diameters = [_lognormal(objects_rng, 40.0, 12.0, len(c)) for _, _, c in specs]
    return colour_field(scenario, params, SEED, 0, specs, diameters)


def ndimage_route(labels, green, red, g_level, r_level, pixel_um):
    """Area, diameter, centroid and pixel fractions with plain scipy.ndimage."""
    index = np.arange(1, int(labels.max()) + 1)
    ones = np.ones(labels.shape, dtype=np.float64)
    area = ndimage.sum_labels(ones, labels, index)
    centre = np.array(ndimage.center_of_mass(ones, labels, index))
    g = ndimage.sum_labels((green > g_level).astype(np.float64), labels, index) / area
    r = ndimage.sum_labels((red > r_level).astype(np.float64), labels, index) / area
    return pd.DataFrame(
        {
            "label": index,
            "area_um2": area * pixel_um**2,
            "diameter_um": 2 * np.sqrt(area / np.pi) * pixel_um,
            "y_um": centre[:, 0] * pixel_um,
            "x_um": centre[:, 1] * pixel_um,
            "green_fraction": g,
            "red_fraction": r,
        }
    )


def speed_section() -> list[str]:
    field = speed_field()
    seg, col = SegmentParams(), ColourParams()

    def run():
        labels = segment_clusters(field.transmission, seg, field.pixel_um)
        fr = colour_fractions(labels, field.green, field.red, col)
        classify(fr["green_fraction"], fr["red_fraction"], col.fraction_threshold)
        return labels, fr

    t_all, (labels, fr) = time_best(run)
    t_seg, _ = time_best(lambda: segment_clusters(field.transmission, seg, field.pixel_um))
    ours = lambda: measure_clusters(labels, field.pixel_um).merge(  # noqa: E731
        colour_fractions(labels, field.green, field.red, col), on="label"
    )
    g_level, r_level = fr["green_threshold"].iloc[0], fr["red_threshold"].iloc[0]
    t_ours, mine = time_best(ours)
    t_nd, other = time_best(
        lambda: ndimage_route(labels, field.green, field.red, g_level, r_level, field.pixel_um)
    )
    cols = ["area_um2", "diameter_um", "y_um", "x_um", "green_fraction", "red_fraction"]
    diff = mine[cols].to_numpy() - other[cols].to_numpy()
    m = match_objects(field.truth_labels, labels)
    tr = field.truth
    ignored = tr["touches_border"] | (tr["diameter_um"] < seg.min_diameter_um)
    s = detection_scores(
        m, tr.loc[~ignored, "object"], np.unique(labels[labels > 0]), tr.loc[ignored, "object"]
    )
    lines = [
        "## 1. One 2048 x 2048 three-channel field, one core",
        "",
        f"- clusters in the truth (not cut by the edge): {int((~tr['touches_border']).sum())}; segmented: "
        f"{int(labels.max())}; detection F1 {s['f1']:.3f}",
        f"- segmentation + colour classes: **{t_all:.2f} s** (best of 3; segmentation alone {t_seg:.2f} s); "
        "target < 5 s",
        "",
        "## 2. Per-cluster measurements against plain scipy.ndimage (same labels)",
        "",
        "| quantity | max abs difference | mean abs difference |",
        "|---|---|---|",
    ]
    for k, c in enumerate(cols):
        lines.append(f"| {c} | {np.abs(diff[:, k]).max():.3g} | {np.abs(diff[:, k]).mean():.3g} |")
    lines += [
        "",
        f"- time: regionprops_table + bincount {t_ours * 1e3:.1f} ms, scipy.ndimage {t_nd * 1e3:.1f} ms "
        f"(ratio ours / ndimage = {t_ours / t_nd:.2f}), {len(mine)} clusters",
        "",
    ]
    return lines


def study_config(quick: bool) -> ImagesConfig:
    """The paper-scale images config (config/config.yaml's defaults); ``--quick`` counts a third of
    the colour clusters and a fifth of the Figure 5c, 5d groups."""
    cfg = ImagesConfig()
    if quick:
        cfg = replace(
            cfg,
            colour=replace(cfg.colour, n_fraction=1 / 3),
            sizes=replace(cfg.sizes, n_fraction=0.2),
        )
    return cfg


STEPS = {
    "colour": colour_condition_tables,
    "strain": strain_tables,
    "tube": tube_tables,
    "scars": scar_tables,
}


def _run(job):
    kind, name, cfg = job
    t0 = time.perf_counter()
    tables = STEPS[kind](cfg, SEED, name)
    return kind, name, time.perf_counter() - t0, tables


def run_jobs(cfg: ImagesConfig) -> tuple[dict, dict]:
    """Every job of the images workflow (one per condition, strain, tube), 2 worker processes,
    largest first: ({kind: joined tables}, {(kind, name): seconds})."""
    jobs = [("strain", s, cfg) for s in ("ace2 rsr1 mac", "ace2 mac", "ace2", "ace2 rsr1")]
    jobs += [("tube", t, cfg) for t in TUBES] + [("colour", c, cfg) for c in CONDITIONS]
    jobs += [("scars", s, cfg) for s in SCAR_STRAINS]
    parts, seconds = {}, {}
    with ProcessPoolExecutor(2) as pool:
        for kind, name, sec, tables in pool.map(_run, jobs):
            parts.setdefault(kind, []).append(tables)
            seconds[(kind, name)] = sec
    joined = {kind: {key: _join([t[key] for t in ts]) for key in ts[0]} for kind, ts in parts.items()}
    return joined, seconds


def _join(tables: list[pd.DataFrame]) -> pd.DataFrame:
    """The jobs' tables of one name joined (the empty ones left out, or the first if all are)."""
    filled = [t for t in tables if len(t)]
    return pd.concat(filled, ignore_index=True) if filled else tables[0]


def detection(table: pd.DataFrame, truth: pd.DataFrame, min_diameter_um: float, unit: str) -> dict:
    """F1 of one unit's detections against its eligible truth objects (inside the field, above the
    size filter) and the median |d / d_true - 1| of the matched ones."""
    eligible = truth[~truth["touches_border"].astype(bool) & (truth["diameter_um"] >= min_diameter_um)]
    keys = set(zip(eligible["field"].astype(str), eligible["object"].astype(int), strict=True))
    matched = table[table["object"].notna()]
    mine = [(str(f), int(o)) in keys for f, o in zip(matched["field"], matched["object"], strict=True)]
    tp = int(np.sum(mine))
    fp = int(table["object"].isna().sum())
    fn = len(keys) - tp
    good = matched[np.asarray(mine, bool)]
    err = np.abs(good["diameter_um"] / good["true_diameter_um"] - 1)
    return {
        "unit": unit,
        "fields": table["field"].nunique(),
        "f1": 2 * tp / (2 * tp + fp + fn),
        "median_d_error": float(err.median()),
        "max_d_error": float(err.max()),
    }


def angle_errors(scars: pd.DataFrame, truth: pd.DataFrame) -> np.ndarray:
    """|measured - designed| bud-scar angle (surface parameter, deg), the two of a cell paired in
    sorted order (the assignment of least total error for two scars)."""
    bud = scars[scars["role"] == "bud"]
    errors = []
    for (strain, cell), g in truth.groupby(["strain", "cell"]):
        m = np.sort(bud.loc[(bud["strain"] == strain) & (bud["cell"] == cell), "angle_surface_deg"])
        t = np.sort(g["angle_deg"].to_numpy())
        if m.size == t.size:
            errors += list(np.abs(m - t))
    return np.asarray(errors)


def study_section(quick: bool) -> list[str]:
    cfg = study_config(quick)
    t0 = time.perf_counter()
    parts, seconds = run_jobs(cfg)
    wall = time.perf_counter() - t0
    c, g, v, sc = parts["colour"], parts["strain"], parts["tube"], parts["scars"]
    colour = colour_panels(cfg, c["clusters"], c["truth"], c["examples"])
    sizes = size_panels(cfg, g["groups"], g["design"])
    vortex = vortex_panels(cfg, v["groups"], v["truth"])
    angles = angle_panels(sc["scars"], sc["truth"], sc["cells"])
    rows = paper_rows(
        cfg,
        {
            **colour,
            **sizes,
            "group_summary": vortex["group_summary"],
            "scars": angles["scars"],
            "angle_tests": angles["tests"],
            "cells": sc["cells"],
            "cell_test": angles["cell_test"],
        },
    )
    lines = [
        f"## 3. Figure 5 + S5 + 2a {'at reduced N (--quick)' if quick else 'at the paper N'}, "
        "2 worker processes (the workflow's step functions, one job per condition, strain, tube)",
        "",
        f"- wall time {wall:.0f} s for every job (generation and measurement), summed over jobs "
        f"{sum(seconds.values()):.0f} s; target < 300 s",
        "- per job (s): "
        + ", ".join(f"{k[1]} {s:.0f}" for k, s in sorted(seconds.items(), key=lambda x: -x[1])),
        "",
        "### Accuracy against the synthetic truth",
        "",
        "| unit | fields | F1 | median abs d error | max abs d error |",
        "|---|---|---|---|---|",
    ]
    seg_c, seg_g = cfg.colour.segment.min_diameter_um, cfg.groups.segment.min_diameter_um
    units = [
        detection(t[t["condition"] == n], tr[tr[col] == n], seg, f"{kind}: {n}")
        for kind, t, tr, col, seg, names in (
            ("colour", c["clusters"], c["truth"], "scenario", seg_c, CONDITIONS),
            ("size", g["groups"], g["truth"], "condition", seg_g, STRAINS),
            ("vortex", v["groups"], v["truth"], "condition", seg_g, TUBES),
        )
        for n in names
    ]
    for u in units:
        lines.append(
            f"| {u['unit']} | {u['fields']} | {u['f1']:.3f} | {u['median_d_error']:.4f} | "
            f"{u['max_d_error']:.3f} |"
        )
    default = colour["sweep"][colour["sweep"]["is_default"]]
    lines += [
        "",
        "| condition | n_e measured | truth n_e | truth 95% interval | inside |",
        "|---|---|---|---|---|",
    ]
    for r in default.to_dict("records"):
        lines.append(
            f"| {r['condition']} | {r['n_e']:.3f} | {r['n_e_true']:.3f} | "
            f"[{r['n_e_true_low']:.3f}, {r['n_e_true_high']:.3f}] | {r['within_interval']} |"
        )
    err = angle_errors(sc["scars"], sc["truth"])
    lines += [
        "",
        f"- bud-scar angle error: median {np.median(err):.2f} deg, max {err.max():.2f} deg over "
        f"{err.size} scars",
        "",
        "### Paper rows",
        "",
        "| key | value | verdict | note |",
        "|---|---|---|---|",
    ]
    for r in rows:
        value = f"{r.value:.4g}" if isinstance(r.value, float) else r.value
        lines.append(f"| {r.key} | {value} | {r.verdict} | {r.note} |")
    return lines + [""]


def _seed_job(job):
    kind, name, cfg, seed = job
    return kind, name, seed, STEPS[kind](cfg, seed, name)


def seed_t_values(cfg: ImagesConfig, seeds, with_sizes: bool) -> pd.DataFrame:
    """Design and measured pooled t of Figure S5 (angles, cell diameters) and, ``with_sizes``,
    Figure 5c, 5d for every seed (2 worker processes): one row per (seed, key)."""
    jobs = [("scars", s, cfg, seed) for seed in seeds for s in SCAR_STRAINS]
    if with_sizes:
        jobs += [("strain", s, cfg, seed) for seed in seeds for s in STRAINS]
    parts = {}
    with ProcessPoolExecutor(2) as pool:
        for kind, _, seed, tables in pool.map(_seed_job, jobs):
            parts.setdefault((kind, seed), []).append(tables)
    rows = []
    for seed in seeds:
        sc = {k: _join([t[k] for t in parts[("scars", seed)]]) for k in ("scars", "truth", "cells")}
        angles = angle_panels(sc["scars"], sc["truth"], sc["cells"])
        for key, table in (("figS5_t", angles["tests"]), ("figS5_cell_t", angles["cell_test"])):
            r = table.iloc[0]
            rows.append({"seed": seed, "key": key, "design": r["t_design"], "measured": r["t_pooled"]})
        if with_sizes:
            g = {k: _join([t[k] for t in parts[("strain", seed)]]) for k in ("groups", "design")}
            for r in size_panels(cfg, g["groups"], g["design"])["comparisons"].to_dict("records"):
                rows.append({"seed": seed, "key": f"{r['figure']}_t", "design": r["t_design"],
                             "measured": r["t_pooled"]})
    return pd.DataFrame(rows)


def seed_section(quick: bool) -> list[str]:
    """How far the measurement moves each t, over seeds, beside the paper's rounding."""
    seeds = (11, 12, 13) if quick else (11, 12, 13, 14, 15, 16)
    t0 = time.perf_counter()
    table = seed_t_values(study_config(quick), seeds, with_sizes=not quick)
    table["shift"] = table["measured"] - table["design"]
    lines = [
        f"## 4. Measured minus designed t over {len(seeds)} seeds ({time.perf_counter() - t0:.0f} s)",
        "",
        "Each seed draws new synthetic inputs from the paper's summary statistics (the design's t is "
        "the paper's by construction) and measures them. The paper prints each t to its last digit: "
        "'within rounding' means |shift| <= half a unit of that digit."
        + (" Sizes left out in --quick." if quick else ""),
        "",
        "| t | paper | half a unit of its last digit | mean shift | sd of shift | max abs shift | "
        "seeds within rounding |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, g in table.groupby("key", sort=False):
        value = reported(key).value
        half = 0.5 * 10.0 ** -len(f"{abs(float(value))}".split(".")[1])
        lines.append(
            f"| {key} | {value} | {half:g} | {g['shift'].mean():+.3f} | {g['shift'].std():.3f} | "
            f"{g['shift'].abs().max():.3f} | {int((g['shift'].abs() <= half).sum())} of {len(g)} |"
        )
    return lines + [""]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    lines = [
        "# Image measurements benchmark" + (" (--quick)" if args.quick else ""),
        "",
        f"Machine: {os.cpu_count()} cores; load average at start "
        f"{load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}",
        "",
    ]
    lines += speed_section()
    lines += study_section(args.quick)
    lines += seed_section(args.quick)
    load1 = os.getloadavg()
    lines += [
        f"Load average at end {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}; "
        f"total {time.perf_counter() - t0:.0f} s",
        "",
    ]
    out = Path(__file__).parent / "results" / "images.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
