"""Benchmark of the sensitivity study: the protocol kernel against today's kernel on the same
scene (the readings' generality must not slow today's reading), the cost of one pair per reading,
and the study's job times from a finished run.

Run: ``python benchmarks/bench_sensitivity.py [--quick] [--results DIR]``; writes
benchmarks/results/sensitivity.md. Times are CPU seconds (``time.process_time``, one numba thread,
kernels compiled before timing) and wall seconds; the load average is recorded at start and end.
Peer: ``tangle.motion.kernels_motion.push_and_jiggle`` (today's kernel) against
``kernels_protocol.push_and_jiggle_protocol`` with today's rules: the same inputs, the same
outputs (checked bit for bit), so the comparison is at matched accuracy. ``--results`` sums the
CPU and wall times of the ``sensitivity_*`` jobs of a finished run (Snakemake benchmark files).
"""

from __future__ import annotations

import argparse
import glob
import os
import time
from pathlib import Path

import numba
import numpy as np
import pandas as pd

from tangle.geometry.pose import random_axes, random_translations
from tangle.motion import kernels_motion as km
from tangle.motion import kernels_protocol as kp
from tangle.motion.jiggle import _point_bundle, protocol_rules
from tangle.motion.scene import Scene
from tangle.rng import generator
from tangle.trees.growth import GrowthParams
from tangle.trees.push import EFFECTS, PushParams, apart_placement, apart_trajectories
from tangle.workflow.sensitivity import READINGS, reading_protocol

SEED = 20240611


def load() -> str:
    return "/".join(f"{x:.1f}" for x in os.getloadavg())


def timed(fn, *args):
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn(*args)
    return out, time.process_time() - c0, time.perf_counter() - w0


def kernel_peers(replicates: int, kicks: int, cycles: int) -> pd.DataFrame:
    """Today's kernel and the protocol kernel with today's rules on the same tree pairs."""
    g, push = GrowthParams(), PushParams()
    jp = push.jiggle(cycles, kicks)
    rows = []
    for r in range(replicates):
        static, moving, _, _, _ = apart_placement(g, push, SEED, r)
        scene = Scene("bench", (static, moving), EFFECTS, moving=1)
        rng = generator(SEED, "bench", r)
        n = cycles * kicks
        tr, ax, u = random_translations(rng, n, 2.0), random_axes(rng, n), rng.random(n)
        head = (np.array(moving.pose.quaternion), np.array(moving.pose.translation),
                np.ascontiguousarray(moving.centre_of_mass), static.centre_of_mass_world)
        coll, ov = scene.collision_arguments(), scene.overlap_arguments("trilinear")
        angle = np.deg2rad(2.0)
        old, c_old, w_old = timed(km.push_and_jiggle, *head, 0.5, 10_000, cycles, kicks, tr, ax, angle, u,
                                  10.0, coll, ov)
        new, c_new, w_new = timed(kp.push_and_jiggle_protocol, *head, cycles, kicks, tr, ax, angle, u, coll,
                                  ov, _point_bundle(scene), protocol_rules(scene, jp))
        same = bool(np.array_equal(old[0], new[0]) and np.array_equal(old[2], new[2]))
        rows.append(dict(replicate=r, today_cpu_s=c_old, protocol_cpu_s=c_new, today_wall_s=w_old,
                         protocol_wall_s=w_new, bit_identical=same))
    return pd.DataFrame(rows)


def reading_costs(names, kicks, cycles: int) -> pd.DataFrame:
    """CPU seconds of one pair (bodies, push and jiggle) per reading and kick count."""
    g, push = GrowthParams(), PushParams()
    rows = []
    for name in names:
        proto = reading_protocol(name, g.diameter_units)
        for k in kicks:
            _, cpu, wall = timed(apart_trajectories, g, push, SEED, 0, 1, cycles, k, proto)
            rows.append(dict(reading=name, kicks_per_cycle=k, cpu_s_per_pair=cpu, wall_s_per_pair=wall))
    return pd.DataFrame(rows)


def workflow_times(results: Path) -> pd.DataFrame:
    rows = []
    for f in glob.glob(str(results / "benchmarks" / "sensitivity_*.tsv")):
        t = pd.read_csv(f, sep="\t").iloc[-1]
        name = Path(f).stem
        rule = next(r for r in ("sensitivity_apart", "sensitivity_control", "sensitivity_sem_blocks",
                                "sensitivity_sem_knobs", "sensitivity_sem_errors", "sensitivity_sem_caging",
                                "sensitivity_sem_tables", "sensitivity_trees_tables", "sensitivity_notes")
                    if name.startswith(r))
        rows.append(dict(rule=rule, job=name, wall_s=float(t["s"]), cpu_s=float(t["cpu_time"])))
    return pd.DataFrame(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer pairs and readings (< 5 min)")
    ap.add_argument("--results", type=Path, default=None, help="a finished run's results/ folder")
    args = ap.parse_args()
    numba.set_num_threads(1)
    start = load()
    kernel_peers(1, 2, 1)  # compile outside the timings
    peers = kernel_peers(1 if args.quick else 3, 25, 5 if args.quick else 25)
    names = ("today", "points") if args.quick else tuple(READINGS)
    costs = reading_costs(names, (25,) if args.quick else (25, 100), 5 if args.quick else 25)
    lines = ["# Sensitivity study benchmark", "",
             f"Load average at the start: {start} ({os.cpu_count()} cores).", "",
             "## Today's kernel against the protocol kernel with today's rules (same scene, CPU s)", "",
             peers.to_markdown(index=False, floatfmt=".4g"), "",
             f"Protocol / today CPU time: {peers['protocol_cpu_s'].sum() / peers['today_cpu_s'].sum():.3g} "
             f"(bit identical: {bool(peers['bit_identical'].all())}).", "",
             "## One pair per reading (bodies, push and jiggle; CPU s)", "",
             costs.to_markdown(index=False, floatfmt=".4g"), ""]
    if args.results is not None:
        wt = workflow_times(args.results)
        per = wt.groupby("rule")[["wall_s", "cpu_s"]].agg(["count", "sum"]).reset_index()
        cpu = wt["cpu_s"].sum()
        lines += ["## Jobs of a finished `sensitivity` run", "", per.to_markdown(index=False, floatfmt=".4g"),
                  "", f"Sum of job CPU times: {cpu:.4g} s ({cpu / 2 / 60:.3g} min on two cores if both "
                  f"stay busy); sum of job wall times: {wt['wall_s'].sum():.4g} s.", ""]
    lines += [f"Load average at the end: {load()}.", ""]
    text = "\n".join(lines)
    print(text)
    out = Path(__file__).parent / "results" / "sensitivity.md"
    out.write_text(text)


if __name__ == "__main__":
    main()
