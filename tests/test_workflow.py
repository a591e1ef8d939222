"""The workflow through its command line: smoke run end to end, config validation, lint."""

from __future__ import annotations

import json
import re

import pandas as pd
import pytest
from workflow_helpers import REPO, copy_workflow, snakemake

from tangle.config import load_yaml
from tangle.paper import REPORTED, VERDICTS

pytestmark = pytest.mark.workflow


def registered_figures(workdir) -> list[str]:
    """Figure targets the workflow defines, read from a dry run's job list."""
    proc = snakemake(workdir, "all", "-n", "--cores", "1", "--configfile", "config/smoke.yaml")
    return sorted(set(re.findall(r"results/figures/(\w+)\.png", proc.stdout + proc.stderr)))


def test_smoke_workflow_builds_every_target_with_provenance(smoke_run):
    figures = registered_figures(copy_workflow(smoke_run.parent / "dry"))
    smoke_seed = load_yaml(REPO / "config" / "smoke.yaml")["seed"]
    assert "fig4" in figures and "accuracy" in figures
    for name in figures:
        for ext in ("png", "pdf"):
            out = smoke_run / "results" / "figures" / f"{name}.{ext}"
            assert out.stat().st_size > 5000, out
            prov = json.loads((out.parent / f"{out.name}.provenance.json").read_text())
            assert prov["tangle_version"] and prov["git_commit"]
            assert prov["seed"] is None, "a figure draws no random numbers"
            assert prov["inputs"] and set(prov["input_seeds"]) == set(prov["inputs"]), name
            assert set(prov["input_seeds"].values()) <= {None, smoke_seed}, name
        if name in ("fig2", "fig3"):
            assert smoke_seed in prov["input_seeds"].values(), "its tables are simulated with the seed"
    table = pd.read_csv(smoke_run / "results" / "paper_comparison.csv")
    assert list(table["key"]) == [r.key for r in REPORTED]
    assert set(table["verdict"]) <= set(VERDICTS)
    assert (table["verdict"] != "not yet reproduced").sum() >= 5
    md = (smoke_run / "results" / "paper_comparison.md").read_text()
    assert "| quantity | paper | tangle |" in md


def test_smoke_workflow_rerun_has_nothing_to_do(smoke_run):
    proc = snakemake(smoke_run, "-n", "--cores", "2", "--configfile", "config/smoke.yaml")
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_every_output_carries_provenance(smoke_run):
    """Walk results/: every file is a sidecar, a log or benchmark, or has a sidecar beside it or
    beside the folder output (mesh folder, Zarr store) that holds it."""
    results = smoke_run / "results"
    unexplained = []
    for path in results.rglob("*"):
        rel = path.relative_to(results)
        if path.is_dir() or path.name.endswith(".provenance.json") or rel.parts[0] in ("logs", "benchmarks"):
            continue
        owners = [path, *path.parents[: len(rel.parts) - 1]]
        if not any(o.with_name(o.name + ".provenance.json").is_file() for o in owners):
            unexplained.append(str(rel))
    assert unexplained == []
    for sidecar in results.rglob("*.provenance.json"):
        record = json.loads(sidecar.read_text())
        assert record["git_commit"] and record["tangle_version"], sidecar


def test_report_has_one_entry_per_figure_and_no_warnings(smoke_run):
    proc = snakemake(smoke_run, "--report", "report.html", "--configfile", "config/smoke.yaml")
    text = proc.stdout + proc.stderr
    assert "Report created" in text and "Missing metadata" not in text
    html = (smoke_run / "report.html").read_text()
    for name in registered_figures(copy_workflow(smoke_run.parent / "dry-report")):
        assert f"{name}.png" in html, name
    assert "TOY SCALE RUN" in html and "paper_comparison.csv" in html


def test_every_rule_logs_and_benchmarks(smoke_run):
    logs = list((smoke_run / "results" / "logs").glob("*.log"))
    benchmarks = list((smoke_run / "results" / "benchmarks").glob("*.tsv"))
    assert len(logs) >= 3 and len(benchmarks) == len(logs)


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (["seed=-3"], "seed: -3 is out of range"),
        (["sede=3"], "unknown key 'sede' (did you mean 'seed'?)"),
        (["seed=abc"], "seed: 'abc' has the wrong type"),
    ],
)
def test_bad_config_fails_before_any_job_with_the_key_named(tmp_path, override, message):
    workdir = copy_workflow(tmp_path)
    proc = snakemake(workdir, "--cores", "1", "--config", *override, check=False)
    assert proc.returncode != 0
    assert message in proc.stdout + proc.stderr
    assert not (workdir / "results").exists()


def test_lint_has_no_lint_but_the_conda_one(tmp_path):
    proc = snakemake(REPO, "--lint", "--cores", "1", check=False)
    text = proc.stdout + proc.stderr
    lints = [line.strip() for line in text.splitlines() if line.startswith("    * ")]
    others = [t for t in lints if "conda environment or container" not in t]
    assert "Traceback" not in text
    assert others == [], text[-4000:]


def test_numbers_do_not_depend_on_cores_or_on_the_split_into_jobs(smoke_run, tmp_path):
    """The push-and-jiggle ensemble rerun with one core and one replicate per job gives the same
    rows, to the bit, as the smoke run (two cores, all three replicates in one job)."""
    workdir = copy_workflow(tmp_path / "split")
    (workdir / "split.yaml").write_text("trees:\n  block_size: 1\n")
    kicks = (5, 10)
    blocks = [f"results/trees/push_k{k}_b{b}.csv" for k in kicks for b in range(3)]
    snakemake(workdir, *blocks, "--cores", "1", "--configfile", "config/smoke.yaml", "split.yaml")
    for k in kicks:
        one_by_one = [(workdir / f"results/trees/push_k{k}_b{b}.csv").read_text().splitlines(True)
                      for b in range(3)]
        together = (smoke_run / f"results/trees/push_k{k}_b0.csv").read_text().splitlines(True)
        assert len(together) == 1 + 3 * (len(one_by_one[0]) - 1)
        assert one_by_one[0][:1] + [row for rows in one_by_one for row in rows[1:]] == together
