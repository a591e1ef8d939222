"""Interrupted runs resume with the plain command and give the tables of an uninterrupted run.

A job stopped by SIGTERM (what a Slurm time limit sends) or SIGINT, Snakemake stopped by Ctrl-C
(SIGINT to its process group) or by kill -9: in each case the plain command (the default profile
sets rerun-incomplete) finishes, the table equals, byte for byte, the one an uninterrupted run
wrote, and no scratch folder is left behind.
"""

from __future__ import annotations

import os
import signal
import time

import pytest
from workflow_helpers import copy_workflow, snakemake

pytestmark = pytest.mark.workflow

TARGET = "results/meanfield/traversal_scans.csv"
# the job is stopped (SIGSTOP) as soon as its log names it, so a few seconds of work suffice
ARGS = (TARGET, "--cores", "1", "--configfile", "config/smoke.yaml")


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> bytes:
    workdir = copy_workflow(tmp_path_factory.mktemp("uninterrupted"))
    snakemake(workdir, *ARGS)
    return (workdir / TARGET).read_bytes()


JOB = ("meanfield_scans", "results/logs/meanfield_scans.log", "rule meanfield_scans")


def stop_job(run, sig) -> None:
    run.interrupt_job(*JOB, sig)


def ctrl_c_snakemake(run, sig) -> None:
    job = run.pause_job(*JOB)
    os.killpg(run.proc.pid, signal.SIGINT)  # the job is in Snakemake's process group
    os.kill(job, signal.SIGCONT)


def kill_snakemake(run, sig) -> None:
    job = run.pause_job(*JOB)
    run.signal(signal.SIGKILL)
    os.kill(job, signal.SIGCONT)
    deadline = time.monotonic() + 600  # the orphaned job runs on, as it would for a user
    while time.monotonic() < deadline and os.path.exists(f"/proc/{job}"):
        time.sleep(0.5)


@pytest.mark.parametrize(("interrupt", "sig"), [
    (stop_job, signal.SIGTERM), (stop_job, signal.SIGINT),
    (ctrl_c_snakemake, signal.SIGINT), (kill_snakemake, signal.SIGKILL),
], ids=["SIGTERM to the job", "SIGINT to the job", "Ctrl-C to snakemake", "kill -9 of snakemake"])
def test_the_plain_command_resumes(tmp_path, background, reference, interrupt, sig):
    workdir = copy_workflow(tmp_path)
    run = background(workdir, *ARGS)
    interrupt(run, sig)
    rc, out = run.finish()
    if interrupt is not kill_snakemake:
        assert rc != 0, out[-2000:]
        assert not (workdir / TARGET).exists(), "an interrupted job left its output"
    proc = snakemake(workdir, *ARGS)  # the plain command, as the README gives it
    assert (workdir / TARGET).read_bytes() == reference, proc.stdout[-2000:] + proc.stderr[-2000:]
    scratch = workdir / "results" / ".scratch"
    assert not scratch.exists() or not any(scratch.iterdir())
