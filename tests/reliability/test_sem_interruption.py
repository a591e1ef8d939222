"""Killed SEM jobs leave nothing behind: a blockwise ``sem_cells`` or ``sem_branches`` stopped by
SIGTERM (what a Slurm time limit sends) or kill -9 while it writes its label volume or meshes, then
the plain command: every file under ``results/`` is the uninterrupted run's (no label volume, no
scratch folder, no half-written store left over), and the tables, label chunks and meshes are equal
byte for byte."""

from __future__ import annotations

import signal
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from workflow_helpers import copy_workflow, snakemake

pytestmark = pytest.mark.workflow

BLOCKWISE = "sem:\n  max_in_memory_voxels: 0\n"  # every stack through the blockwise chain
ARGS = ("sem_branches", "--cores", "1", "--configfile", "config/smoke.yaml", "blockwise.yaml")
# bookkeeping that differs between any two runs: timings in sidecars, logs and benchmark files
VARIES = (".provenance.json", ".log", ".tsv")


def content(path: Path) -> bytes | None:
    """What must not change between runs: the bytes, a PNG's pixels (its metadata holds the
    provenance, with the time of the run), nothing of run-to-run bookkeeping."""
    if path.name.endswith(VARIES):
        return None
    if path.suffix == ".png":
        return np.asarray(Image.open(path)).tobytes()
    return path.read_bytes()


def result_files(workdir) -> dict[str, bytes | None]:
    """Every file under ``results/``: relative path -> :func:`content`."""
    root = workdir / "results"
    return {str(p.relative_to(root)): content(p) for p in sorted(root.rglob("*")) if p.is_file()}


def workflow_copy(path):
    workdir = copy_workflow(path)
    (workdir / "blockwise.yaml").write_text(BLOCKWISE)
    return workdir


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    workdir = workflow_copy(tmp_path_factory.mktemp("sem-uninterrupted"))
    snakemake(workdir, *ARGS)
    return result_files(workdir)


@pytest.mark.parametrize(("rule", "while_writing", "sig"), [
    ("sem_cells", "segmentation blocks: 0/", signal.SIGTERM),
    ("sem_branches", "branch surfaces: 0/", signal.SIGKILL),
], ids=["SIGTERM to sem_cells", "kill -9 of sem_branches"])
def test_a_killed_blockwise_sem_job_leaves_nothing_after_the_plain_rerun(
        tmp_path, background, uninterrupted, rule, while_writing, sig):
    workdir = workflow_copy(tmp_path)
    run = background(workdir, *ARGS)
    run.interrupt_job(rule, f"results/logs/{rule}.log", while_writing, sig)
    rc, out = run.finish()
    assert rc != 0, out[-2000:]
    snakemake(workdir, *ARGS)  # the plain command
    got = result_files(workdir)
    assert sorted(set(got) ^ set(uninterrupted)) == []  # no leftover, nothing missing
    assert [name for name in got if got[name] != uninterrupted[name]] == []
