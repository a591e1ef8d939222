"""Wall and CPU time of workflow targets, run as a user runs them.

Run as ``python benchmarks/bench_workflow.py --workdir CLONE TARGET ...`` in a clean clone of the
repository: runs ``snakemake --cores 2 TARGET ...`` there, times it and writes a section of
``benchmarks/results/workflow.md`` (one per set of targets) with the wall time, the load average
before and after, and per rule the jobs, their summed wall time, CPU time and peak memory, from
the ``results/benchmarks/`` files Snakemake writes. ``--wall-s S`` summarises a run already made in
``CLONE`` (wall time ``S`` measured by the caller) instead of running it.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from bench_sem import replace_section  # noqa: E402

RESULTS = Path(__file__).parent / "results" / "workflow.md"


def rule_names(workdir: Path) -> list[str]:
    """The workflow's rules (``snakemake --list-rules``), longest first."""
    out = subprocess.run(["snakemake", "--list-rules"], cwd=workdir, check=True, capture_output=True,
                         text=True)
    return sorted(out.stdout.split(), key=len, reverse=True)


def rule_of(path: Path, rules: list[str]) -> str:
    """The rule a benchmark file belongs to: the longest rule name its stem is or starts with
    followed by ``_`` (a fan-out's files carry the wildcard values after the rule's name)."""
    return next((r for r in rules if path.stem == r or path.stem.startswith(r + "_")), path.stem)


def job_table(workdir: Path) -> pd.DataFrame:
    """One row per benchmark file of ``workdir/results/benchmarks``: rule, wall s, CPU s, peak MB."""
    rows, rules = [], rule_names(workdir)
    for path in sorted((workdir / "results" / "benchmarks").glob("*.tsv")):
        t = pd.read_csv(path, sep="\t")
        rows.append({"job": path.stem, "rule": rule_of(path, rules), "wall_s": float(t["s"].iloc[0]),
                     "cpu_s": float(t["cpu_time"].iloc[0]), "max_rss_mb": float(t["max_rss"].iloc[0])})
    if not rows:
        raise SystemExit(f"no benchmark files under {workdir}/results/benchmarks: run the targets first")
    return pd.DataFrame(rows)


def section(targets, wall_s: float, loads, jobs: pd.DataFrame, note: str) -> list[str]:
    """The Markdown lines of one run's section."""
    by_rule = jobs.groupby("rule").agg(jobs=("job", "size"), wall_s=("wall_s", "sum"), cpu_s=("cpu_s", "sum"),
                                      max_rss_mb=("max_rss_mb", "max"))
    lines = [
        f"## `snakemake --cores 2 {' '.join(targets)}`\n",
        f"{len(jobs)} jobs, **{wall_s:.0f} s wall** ({wall_s / 60:.1f} min), {jobs['cpu_s'].sum():.0f} CPU s "
        f"summed over the jobs{loads}. {note}\n",
        "| rule | jobs | wall s (sum) | CPU s (sum) | peak RSS MB |",
        "| --- | --- | --- | --- | --- |",
    ]
    for rule, r in by_rule.sort_values("cpu_s", ascending=False).iterrows():
        lines.append(f"| {rule} | {int(r.jobs)} | {r.wall_s:.1f} | {r.cpu_s:.1f} | {r.max_rss_mb:.0f} |")
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workdir", type=Path, required=True, help="a clean clone of the repository")
    ap.add_argument("--wall-s", type=float, help="summarise a finished run of this wall time instead")
    ap.add_argument("--note", default="",
                    help="what else the machine did during the run (and its load, with --wall-s)")
    ap.add_argument("targets", nargs="+")
    args = ap.parse_args()
    load = lambda: "(" + ", ".join(f"{x:.2f}" for x in os.getloadavg()) + ")"  # noqa: E731
    if args.wall_s is None:
        before = load()
        t0 = time.perf_counter()
        subprocess.run(["snakemake", "--cores", "2", *args.targets], cwd=args.workdir, check=True)
        wall = time.perf_counter() - t0
        loads = f"; load average (1, 5, 15 min) before {before}, after {load()}"
    else:
        wall, loads = args.wall_s, ""
    jobs = job_table(args.workdir)
    key = " ".join(args.targets)
    lines = section(args.targets, wall, loads, jobs, args.note)
    if not RESULTS.is_file():
        RESULTS.write_text("# Workflow targets at paper scale on two cores\n\n"
                           "`python benchmarks/bench_workflow.py --workdir CLONE TARGET ...` "
                           "(module docstring).\n")
    replace_section(RESULTS, f"<!-- run: {key} -->", f"<!-- /run: {key} -->", lines)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
