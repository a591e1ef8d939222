"""The blockwise SEM chain fanned out into group jobs (``sem.block_jobs``) through the command
line: its tables, labels and meshes equal the one-job chain's byte for byte; a group job killed
mid-run is retried alone (``--retries 1``) and a run killed mid-stage (Snakemake and the job it ran,
kill -9) resumes, with the plain command, with only the groups that had not finished."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest
from workflow_helpers import copy_workflow, planned_jobs, snakemake

pytestmark = pytest.mark.workflow

BLOCKS = "  block_voxels: 32\n"  # the smoke stack (64^3 voxels) in 8 blocks
ONE_JOB = "sem:\n  max_in_memory_voxels: 0\n" + BLOCKS
FAN_OUT = "sem:\n  block_jobs: 3\n" + BLOCKS
ARGS = ("sem_branches", "--cores", "1", "--configfile", "config/smoke.yaml", "chain.yaml")
TABLES = ("sem/cells.csv", "sem/cell_branches.csv", "sem/bonds.csv", "sem/branches.csv",
          "sem/penetrations.csv", "figures/fig2/panel_f_coordination.csv", "sem/labels.tif")


def workflow_copy(path: Path, chain: str) -> Path:
    workdir = copy_workflow(path)
    (workdir / "chain.yaml").write_text(chain)
    return workdir


def outputs(workdir: Path) -> dict[str, bytes]:
    """The chain's tables, label TIFF and meshes: name -> bytes."""
    root = workdir / "results"
    meshes = sorted((root / "sem" / "meshes").glob("*.ply"))
    return {name: (root / name).read_bytes() for name in TABLES} | {
        f"mesh {p.name}": p.read_bytes() for p in meshes}


@pytest.fixture(scope="module")
def one_job(tmp_path_factory):
    workdir = workflow_copy(tmp_path_factory.mktemp("sem-one-job"), ONE_JOB)
    snakemake(workdir, *ARGS)
    return outputs(workdir)


def test_the_fanned_out_chain_equals_the_one_job_chain_byte_for_byte(tmp_path, one_job):
    workdir = workflow_copy(tmp_path, FAN_OUT)
    jobs = planned_jobs(workdir, *ARGS)
    assert {rule: jobs.get(rule) for rule in ("sem_cells_plan", "sem_cells_group", "sem_cells",
                                              "sem_contacts_group", "sem_bonds", "sem_geometry_group",
                                              "sem_branches")} == {
        "sem_cells_plan": 1, "sem_cells_group": 3, "sem_cells": 1, "sem_contacts_group": 3, "sem_bonds": 1,
        "sem_geometry_group": 3, "sem_branches": 1}
    snakemake(workdir, *ARGS)
    got = outputs(workdir)
    assert sum(name.startswith("mesh") for name in got) >= 4
    assert [name for name in one_job if got.get(name) != one_job[name]] == []
    assert sorted(got) == sorted(one_job)
    # the plan of this split: 3 jobs per fanned-out stage, and the projections for larger cubes
    snakemake(workdir, "sem_plan", *ARGS[1:])
    plan = (workdir / "results" / "sem" / "plan.md").read_text()
    assert "| cells: block groups | 3 |" in plan and "| branch geometry: branch groups | 3 |" in plan
    assert "| 4000^3 at 0.5 um | 256 |" in plan
    assert (workdir / "results" / "sem" / "plan.md.provenance.json").is_file()


def _stop_mid_run(run, rule: str, group: int, news: str) -> int:
    """SIGSTOP the job of ``rule`` group ``group`` as soon as its log says ``news`` (checked not
    done by then); its pid."""
    log = f"results/logs/{rule}_{group}.log"
    run.wait_for_log(log, news)
    pid = run.job_pid(f"{rule}.py")  # --cores 1: the one job of the rule running now
    os.kill(pid, signal.SIGSTOP)
    assert "done in" not in (run.workdir / log).read_text(), "the job finished before it was stopped"
    return pid


def test_a_killed_group_job_is_retried_alone_and_an_interrupted_run_resumes_with_the_missing_groups(
        tmp_path, background, one_job):
    workdir = workflow_copy(tmp_path, FAN_OUT)
    run = background(workdir, *ARGS, "--retries", "1")
    os.kill(_stop_mid_run(run, "sem_cells_group", 1, "segmentation blocks of group 1: 0/"), signal.SIGKILL)
    job = _stop_mid_run(run, "sem_geometry_group", 1, "branch surfaces: 0/")
    run.signal(signal.SIGKILL)  # the main Snakemake dies (kill -9, a lost login node) ...
    os.kill(job, signal.SIGKILL)  # ... and so does the job it was running (a lost compute node)
    rc, out = run.finish()
    assert rc != 0, out[-3000:]
    # the killed cells job ran twice, its neighbours once; the run went on to the geometry stage
    assert out.count("Cells of block group 1") == 2 and out.count("Cells of block group 0") == 1, out[-3000:]
    assert "Trying to restart job" in out
    blocks = workdir / "results" / "sem" / "blocks"
    unfinished = [g for g in range(3) if not (blocks / f"geometry_{g}.pkl").exists()]
    assert 1 in unfinished
    left = planned_jobs(workdir, *ARGS)  # only the unfinished geometry groups and the last merge
    assert left == {"sem_geometry_group": len(unfinished), "sem_branches": 1}, left
    snakemake(workdir, *ARGS)  # the plain command
    got = outputs(workdir)
    assert [name for name in one_job if got.get(name) != one_job[name]] == []
