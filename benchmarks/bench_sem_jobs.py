"""The blockwise SEM chain as group jobs through Snakemake: one job on one core against J group jobs
per stage on C cores, on the same synthetic stack, in one benchmark run.

Run as ``python benchmarks/bench_sem_jobs.py [--side-voxels 512] [--runs 1:1,4:2] [--output F]
[--stack-from DIR] [--memory-from RUN] [--keep]``: one copy of the workflow per run in a scratch
folder; the first builds the synthetic stack and the bond model (untimed; or copies them from
``DIR``, a kept run folder of the same size; a change of the rules' code since does not rebuild
them), the others copy them, then ``snakemake sem_branches`` is timed with ``sem.block_jobs: J``
on C cores for every ``J:C`` of ``--runs`` (every stack blockwise: ``max_in_memory_voxels: 0``).
Writes
``benchmarks/results/sem_jobs.md`` (or ``F``): wall times and their ratios to the first run, every
job's seconds and peak memory (Snakemake's benchmark files), whether each run's tables and meshes
are byte-identical to the first's, the per-voxel costs that ``tangle.sem.job_plan`` uses (from the
run with the most jobs; the merges' memory as a line through that run's peaks and those of
``RUN``, a kept fanned-out run folder of another size, else through the origin), and the machine's
load average before and after each timed run.
"""

from __future__ import annotations

import argparse
import filecmp
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
from bench_sem import JOBS_SECTION, replace_section
from timing import load_average

from tangle.sem.block_jobs import load_plan
from tangle.sem.job_plan import MEASURED, MergeMemory, StageCosts, plan_stages, projection_table

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results" / "sem_jobs.md"
SEM_RESULTS = REPO / "benchmarks" / "results" / "sem.md"  # gets the projection section
CORE = 192  # sem.block_voxels of config/config.yaml
# the outputs of the stack and bond-model rules the runs share (the rules' benchmark files are outputs too)
STACK_FILES = ("sem/synthetic", "sem/bond_model.pkl", "benchmarks/sem_synthetic_stack.tsv",
               "benchmarks/sem_calibrate.tsv")
TABLES = ("sem/cells.csv", "sem/cell_branches.csv", "sem/bonds.csv", "sem/branches.csv",
          "sem/penetrations.csv",
          "figures/fig2/panel_f_coordination.csv", "sem/labels.tif")


def settle(below: float = 0.5, longest_s: float = 300.0) -> None:
    """Wait until the 1-minute load average, raised by the untimed stack build just before, falls
    below ``below`` (at most ``longest_s``), so that 'load before' says what the timed run met."""
    start = time.time()
    while os.getloadavg()[0] >= below and time.time() - start < longest_s:
        time.sleep(5)


def workflow_copy(dest: Path, side_voxels: int, voxel_um: float, block_jobs: int) -> Path:
    dest.mkdir(parents=True)
    for name in ("Snakefile", "workflow", "config"):
        src = REPO / name
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, dest / name)
    (dest / "bench.yaml").write_text(
        f"sem:\n  side_um: {side_voxels * voxel_um}\n  synthetic_voxel_um: {voxel_um}\n"
        f"  max_in_memory_voxels: 0\n  block_jobs: {block_jobs}\n")
    return dest


def share_stack(first: Path, work: Path) -> None:
    """Copy the first run's seeded stack and bond model into ``work`` (modification times kept, so
    Snakemake takes them as built)."""
    for name in STACK_FILES:
        src, dest = first / "results" / name, work / "results" / name
        dest.parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if src.is_dir() else shutil.copy2)(src, dest)


def snakemake(workdir: Path, target: str, cores: int) -> float:
    """Wall seconds of ``snakemake target`` on ``cores`` cores in ``workdir``. A changed rule code
    does not rerun a job (the shared stack: one stack for every run, also one built by an older
    commit's code with ``--stack-from``; the timed jobs have no outputs yet)."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "snakemake", target, "--cores", str(cores),
                           "--rerun-triggers", "mtime", "params", "input", "software-env",
                           "--configfile", "config/config.yaml", "bench.yaml"],
                          cwd=workdir, capture_output=True, text=True)
    if proc.returncode:
        raise RuntimeError(f"{target} in {workdir} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return time.perf_counter() - t0


def job_table(workdir: Path, after: float) -> pd.DataFrame:
    """Seconds and peak RSS of every job the timed run made (benchmark files written after ``after``)."""
    rows = []
    for tsv in sorted((workdir / "results" / "benchmarks").glob("*.tsv")):
        if tsv.stat().st_mtime < after:
            continue
        b = pd.read_csv(tsv, sep="\t")
        rows.append({"job": tsv.stem, "seconds": float(b["s"].iloc[0]),
                     "peak_mb": float(b["max_rss"].iloc[0])})
    return pd.DataFrame(rows)


def job_start_seconds(runs: dict) -> tuple[float, str]:
    """The start-up a job pays, from two one-core runs of this benchmark with different job counts
    (the extra job seconds over the extra jobs; the first run and the one-core run with the most
    jobs), else :data:`tangle.sem.job_plan.MEASURED`'s; and where it comes from."""
    one_core = [(name, r) for name, r in runs.items() if r["cores"] == 1]
    if len(one_core) >= 2:
        (name_a, a), (name_b, b) = one_core[0], max(one_core, key=lambda x: len(x[1]["jobs"]))
        extra_jobs = len(b["jobs"]) - len(a["jobs"])
        if extra_jobs > 0:
            extra_s = b["jobs"].seconds.sum() - a["jobs"].seconds.sum()
            return float(extra_s / extra_jobs), f"'{name_b}' against '{name_a}'"
    return MEASURED.job_start_s, MEASURED.source


MERGES = {"cells_merge_mem": "sem_cells", "bonds_mem": "sem_bonds", "tables_mem": "sem_branches"}


def merge_memory(jobs: pd.DataFrame, side_voxels: int, other: tuple[pd.DataFrame, int] | None) -> dict:
    """Each merge's :class:`MergeMemory`: the line through this run's peak and ``other``'s (the jobs
    and side of a fanned-out run of another size; a falling line is taken flat at the larger
    peak), or without it the line through the origin (an upper bound)."""
    def peak(table, rule):
        return float(table.loc[table.job == rule, "peak_mb"].max())

    out = {}
    for field, rule in MERGES.items():
        v1, p1 = float(side_voxels) ** 3, peak(jobs, rule)
        if other is None:
            out[field] = MergeMemory(0.0, p1 * 1e6 / v1)
            continue
        v2, p2 = float(other[1]) ** 3, peak(other[0], rule)
        slope = max((p1 - p2) / (v1 - v2) * 1e6, 0.0)
        out[field] = MergeMemory(max(p1, p2) if slope == 0 else p1 - slope * v1 / 1e6, slope)
    return out


def measured_costs(jobs: pd.DataFrame, side_voxels: int, voxel_um: float, cells: int, branches: int,
                   job_start_s: float, other: tuple[pd.DataFrame, int] | None = None) -> StageCosts:
    """The per-voxel and per-cell costs of :mod:`tangle.sem.job_plan` from the jobs of a fanned-out
    run of ``cells`` cells and ``branches`` kept branches, each stage's job seconds less
    ``job_start_s`` per job, divided by the counts that model multiplies them with (its stages at
    unit costs); the merges' memory from :func:`merge_memory` (with ``other``)."""
    volume = (side_voxels * voxel_um) ** 3
    density = cells / volume
    flat = MergeMemory(0.0, 0.0)
    unit = StageCosts(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0, flat, flat, flat, density, 0.0, 0.0,
                      "unit costs")
    _, cells_stage, merge, contacts, bonds, _, tables = plan_stages((side_voxels,) * 3, voxel_um, CORE, 1,
                                                                    costs=unit)

    def rule(name, column="seconds", how="sum"):
        rows = jobs.loc[jobs.job.str.fullmatch(name), column]
        return float(getattr(rows, how)())

    def work(name):
        return rule(name) - job_start_s * int(jobs.job.str.fullmatch(name).sum())

    return StageCosts(
        plan_s=work("sem_cells_plan"),
        cells_ns=work(r"sem_cells_group_\d+") / cells_stage.seconds_per_job,
        contacts_ns=work(r"sem_contacts_group_\d+") / contacts.seconds_per_job,
        cells_merge_ns=work("sem_cells") / merge.seconds_per_job,
        bonds_ns=work("sem_bonds") / bonds.seconds_per_job,
        tables_ns=work("sem_branches") / tables.seconds_per_job,
        geometry_ms_per_cell=work(r"sem_geometry_group_\d+") / cells * 1e3,
        block_bytes_per_voxel=rule(r"sem_cells_group_\d+", "peak_mb", "max") / cells_stage.mem_mb,
        geometry_peak_mb=rule(r"sem_geometry_group_\d+", "peak_mb", "max"),
        **merge_memory(jobs, side_voxels, other),
        cells_per_um3=density,
        branches_per_um3=branches / volume,
        job_start_s=job_start_s,
        source="benchmarks/results/sem_jobs.md",
    )


def write_sem_section(lines: list[str]) -> None:
    """Put the group-job summary and projections into ``sem.md`` between the markers bench_sem.py
    keeps (:data:`bench_sem.JOBS_SECTION`)."""
    replace_section(SEM_RESULTS, *JOBS_SECTION, lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--side-voxels", type=int, default=512)
    ap.add_argument("--voxel-um", type=float, default=0.25)
    ap.add_argument("--runs", default="1:1,4:2",
                    help="block_jobs:cores of each timed run; the first is the reference of the ratios")
    ap.add_argument("--output", type=Path, default=RESULTS)
    ap.add_argument("--stack-from", type=Path, default=None,
                    help="a workflow folder whose results/ hold the stack and bond model of this side "
                         "and voxel size (a previous run's, kept with --keep): copied, not built")
    ap.add_argument("--memory-from", type=Path, default=None,
                    help="a kept fanned-out run folder of another side: the merges' memory is the line "
                         "through its peaks and this benchmark's")
    ap.add_argument("--keep", action="store_true", help="keep the scratch folder (its run0 can be a "
                    "later run's --stack-from)")
    args = ap.parse_args()
    plan = [tuple(int(x) for x in run.split(":")) for run in args.runs.split(",")]
    scratch = Path(tempfile.mkdtemp(prefix="bench_sem_jobs_"))
    runs = {}
    for k, (jobs, cores) in enumerate(plan):
        name = f"{jobs} job{'s' * (jobs > 1)}, {cores} core{'s' * (cores > 1)}"
        work = workflow_copy(scratch / f"run{k}", args.side_voxels, args.voxel_um, jobs)
        if k or args.stack_from:
            share_stack(args.stack_from or scratch / "run0", work)
        snakemake(work, "sem_calibrate", 2)  # the stack and the bond model (first run), untimed
        settle()
        before, start = load_average(), time.time()
        wall = snakemake(work, "sem_branches", cores)
        runs[name] = {"work": work, "wall": wall, "cores": cores, "load": (before, load_average()),
                      "jobs": job_table(work, start)}
        print(f"{name}: {wall:.1f} s (load {before} -> {load_average()})", flush=True)
    ref = next(iter(runs.values()))
    fan = max(runs.values(), key=lambda r: len(r["jobs"]))  # the costs come from the most jobs
    lines = [f"# The blockwise SEM chain as group jobs: {args.side_voxels}^3 voxels of {args.voxel_um} um",
             "", f"`python benchmarks/bench_sem_jobs.py --side-voxels {args.side_voxels} --runs "
             f"{args.runs}`; `snakemake sem_branches` after the stack and the bond model were built; "
             f"blocks of {CORE}^3 voxels; machine: 2 cores, nothing else running.", "",
             "| run (block_jobs, cores) | wall (s) | / first run | sum of job seconds | load before "
             "| after |",
             "| --- | --- | --- | --- | --- | --- |"]
    for name, r in runs.items():
        lines.append(f"| {name} | {r['wall']:.1f} | {r['wall'] / ref['wall']:.3f} | "
                     f"{r['jobs'].seconds.sum():.1f} | {r['load'][0]} | {r['load'][1]} |")
    lines.append("")
    a = ref["work"] / "results"
    for name, r in list(runs.items())[1:]:
        b = r["work"] / "results"
        same = [t for t in TABLES if filecmp.cmp(a / t, b / t, shallow=False)]
        meshes = [p.name for p in (a / "sem/meshes").glob("*.ply")]
        same_meshes = filecmp.cmpfiles(a / "sem/meshes", b / "sem/meshes", meshes, shallow=False)[0]
        lines += [f"'{name}' against the first run: byte-identical tables {len(same)} of {len(TABLES)} "
                  f"({', '.join(same)}); meshes {len(same_meshes)} of {len(meshes)}.", ""]
    cells = len(pd.read_csv(fan["work"] / "results" / "sem" / "cells.csv"))
    branches = len(pd.read_csv(fan["work"] / "results" / "sem" / "branches.csv"))
    job_start_s, start_source = job_start_seconds(runs)
    other = None
    if args.memory_from is not None:
        other = (job_table(args.memory_from, 0.0),
                 load_plan(args.memory_from / "results" / "sem" / "blocks" / "plan.json").shape[0])
    costs = measured_costs(fan["jobs"], args.side_voxels, args.voxel_um, cells, branches, job_start_s, other)
    cubes = {f"{args.side_voxels}^3": (args.side_voxels,) * 3,
             "800^3 (the paper's 4000^3 cube of 50 nm binned 5x)": (800,) * 3,
             "1024^3": (1024,) * 3, "2048^3": (2048,) * 3, "4000^3": (4000,) * 3}
    summary = [f"## The blockwise chain as group jobs, and projections (`bench_sem_jobs.py`, "
               f"{args.side_voxels}^3)", "", *lines[2:]]
    projection = [
        "### Per-block costs for tangle.sem.job_plan (one core per group job)", "",
        f"From the run '{next(n for n, r in runs.items() if r is fan)}'; the start-up of a job "
        f"({job_start_s:.1f} s) from {start_source}, taken out of the per-voxel costs; the merges' "
        "memory " + (f"through this run's peaks and those of {args.memory_from} ({other[1]}^3)"
                     if other else "through this run's peaks and the origin (an upper bound)") + ".", "",
        "```", repr(costs), "```", "",
        f"### Projected wall time at {args.voxel_um} um voxels (tangle.sem.job_plan, these costs)", "",
        f"Assumptions: the costs above as that run measured them ({fan['cores']} core(s): group jobs "
        f"{fan['cores']} at a time, each slowed by the others sharing the machine, and the merges on up "
        f"to {fan['cores']} threads), the measurement stack's cell density and look; one job per core "
        "and stage, each paying the start-up; every block counted whole; the plan and the merges one "
        "after another; no file-system contention between jobs. At 50 nm the paper's cells are five "
        "times wider in voxels: its 4000^3 cube binned 5x to 0.25 um is the 800^3 row; "
        "the 4000^3 row is a 1 mm cube at 0.25 um. 'serial_hours' is the whole chain on one core. "
        "Beyond about 16 cores the serial merges dominate (the label-volume write of the cells merge "
        "is most of it).", "",
        projection_table(cubes, args.voxel_um, CORE, [1, 2, 16, 64, 256], costs).to_markdown(
            index=False, floatfmt=".2f"), ""]
    lines += projection
    if args.output == RESULTS:
        write_sem_section(summary + projection)
    for name, r in runs.items():
        lines += [f"## Jobs of the run '{name}' (Snakemake benchmark files)", "",
                  r["jobs"].to_markdown(index=False, floatfmt=".1f"), ""]
    args.output.write_text("\n".join(lines))
    print("\n".join(lines))
    if args.keep:
        print(f"kept {scratch}")
    else:
        shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
