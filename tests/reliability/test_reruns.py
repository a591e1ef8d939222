"""Exact reruns: after the smoke workflow, a one-key change, a seed change or a library edit
reruns exactly the jobs that read it (and what depends on their outputs), nothing else."""

from __future__ import annotations

import os
import shutil

import pytest
from workflow_helpers import REPO, copy_workflow, planned_jobs

pytestmark = pytest.mark.workflow

SMOKE = ("--cores", "2", "--configfile", "config/smoke.yaml")


def planned(workdir, *extra: str, env=None) -> dict[str, int]:
    """The jobs a smoke-config dry run with ``extra`` would run."""
    return planned_jobs(workdir, *SMOKE, *extra, env=env)


def override(workdir, name: str, text: str) -> str:
    (workdir / name).write_text(text)
    return name


SENSITIVITY_TREES = {"sensitivity_apart": 2, "sensitivity_control": 2, "sensitivity_trees_tables": 1,
                     "sensitivity_notes": 1, "sensitivity": 1}
SENSITIVITY_SEM = {"sensitivity_sem_errors": 1, "sensitivity_sem_caging": 1, "sensitivity_sem_tables": 1,
                   "sensitivity_notes": 1, "sensitivity": 1}
MEANFIELD = {"meanfield_push": 1, "meanfield_tunnel": 1, "meanfield_traversal_grid": 1,
             "meanfield_paper_rows": 1, "fig4": 1, "paper": 1, "all": 1}


@pytest.mark.parametrize(("name", "text", "expected"), [
    # read by the cluster growth (push, tunnel, the grid's push-through threshold) only
    ("meanfield.yaml", "meanfield:\n  fig4a_snapshots: 4\n", MEANFIELD),
    # read only by the panel table of Figure 3g: the ensembles and the paper rows do not rerun
    ("trees.yaml", "trees:\n  phase:\n    chosen: [[3, 90]]\n",
     {"trees_tables": 1, "fig3": 1, "figS3": 1, "figS4": 1, "all": 1}),
    # read by the push-and-jiggle ensembles (2 kick counts, 3 control rules), a paper-row note and
    # the sensitivity study's tree readings (2 readings of one block each at smoke size)
    ("push.yaml", "trees:\n  push:\n    temperature_units3: 20\n",
     {"trees_push": 2, "trees_control": 3, "trees_tables": 1, "trees_paper_rows": 1, "fig3": 1,
      "figS3": 1, "figS4": 1, **SENSITIVITY_TREES, "paper": 1, "all": 1}),
    # read only by the SEM segmentation-accuracy study
    ("sem.yaml", "sem:\n  accuracy_side_um: 30\n", {"sem_accuracy": 1, "accuracy": 1, "all": 1}),
    # chooses which width Figure 4d shades: read by the porous summary only, not by the runs
    ("porous.yaml", "porous:\n  sd_width_voxels: 8\n",
     {"porous_summary": 1, "porous_paper_rows": 1, "fig4": 1, "paper": 1, "all": 1}),
    # read by the agitation of the most-confined branch, and by the sensitivity study's SEM drag and
    # agitation runs (they read the confinement agitation step's keys)
    ("confinement.yaml", "confinement:\n  caged_replicates: 3\n",
     {"confinement_agitation": 1, "confinement_paper_rows": 1, "fig2": 1, "figS1": 1,
      **SENSITIVITY_SEM, "paper": 1, "all": 1}),
])
def test_a_key_reruns_exactly_the_steps_that_read_it(smoke_run, name, text, expected):
    assert planned(smoke_run) == {}
    assert planned(smoke_run, override(smoke_run, name, text)) == expected


def test_the_readme_example_reruns_the_seeded_steps_only(smoke_run):
    jobs = planned(smoke_run, "--config", "seed=7")
    deterministic = {r for r in jobs if r.startswith("meanfield")}
    assert deterministic == set(), "the mean-field model draws no random numbers"
    seeded = {"engine_accuracy", "sem_synthetic_stack", "sem_calibrate", "sem_cells",
              "sem_quality_stack", "sem_accuracy", "trees_nearby", "trees_push", "trees_control",
              "trees_phase", "trees_renders", "trees_accuracy", "confinement_agitation",
              "porous_runs", "porous_panel_c", "porous_accuracy"}
    assert seeded <= set(jobs)


def test_editing_a_library_module_reruns_the_jobs_that_import_it(smoke_run, tmp_path):
    """The workflow run against a copy of the library: an edit of meanfield/tunnel.py reruns the
    mean-field jobs (all import it through tangle.workflow.meanfield) and what reads their tables."""
    workdir = copy_workflow(tmp_path / "code")
    shutil.copytree(smoke_run / "results", workdir / "results")
    shutil.copytree(smoke_run / ".snakemake", workdir / ".snakemake")
    shutil.copytree(REPO / "src", workdir / "src", ignore=shutil.ignore_patterns("__pycache__"))
    env = {**os.environ, "PYTHONPATH": str(workdir / "src")}
    assert planned(workdir, env=env) == {}, "the copy of the library is the same code"
    tunnel = workdir / "src" / "tangle" / "meanfield" / "tunnel.py"
    tunnel.write_text(tunnel.read_text() + "\n# an edit\n")
    assert planned(workdir, env=env) == {**MEANFIELD, "meanfield_scans": 1, "meanfield_accuracy": 1,
                                         "accuracy": 1}
