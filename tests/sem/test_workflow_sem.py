"""The SEM rules through the snakemake command line on the smoke config: the sem_cells and
sem_branches targets, provenance on every output, exact reruns, the same rules on a user's TIFF
stack through the blockwise path, and a stack with a single branch."""

import json

import numpy as np
import pandas as pd
import pytest
import trimesh
from workflow_helpers import copy_workflow, planned_jobs, snakemake

from tangle import io
from tangle.sem import BondModel, read_stack, select_figure_branches, write_tiff

# the group of the smoke run's readers (tests/conftest.py), set here at import: the session's smoke
# run then runs on one xdist worker for these tests
pytestmark = [pytest.mark.workflow, pytest.mark.xdist_group("smoke_run")]

TARGETS = ("sem_cells", "sem_branches", "results/paper_rows/sem.csv", "results/sem/quality.csv",
           "results/accuracy/sem.csv")
SMOKE = ("--cores", "2", "--configfile", "config/smoke.yaml")


@pytest.fixture
def sem_run(smoke_run):
    """The session's smoke run of the whole workflow (tests/conftest.py): every SEM target is
    among its outputs, so the SEM tests run no workflow of their own to read them."""
    return smoke_run


def test_cells_target_writes_labels_a_tiff_a_table_and_a_slice_check(sem_run):
    r = sem_run / "results/sem"
    labels = read_stack(r / "labels.zarr")
    tiff = read_stack(r / "labels.tif")
    np.testing.assert_array_equal(tiff.read(), labels.read())
    np.testing.assert_allclose(tiff.voxel_um, labels.voxel_um, rtol=1e-6)
    cells = io.read_csv(r / "cells.csv")
    assert cells.label.tolist() == list(range(1, int(labels.read().max()) + 1))
    assert len(cells) > 100 and (cells.voxels > 0).all()
    assert (r / "cell_slices.png").stat().st_size > 20_000
    assert not (sem_run / "results/.scratch").exists() or not any((sem_run / "results/.scratch").iterdir())
    assert not list(r.glob(".sem-labels-*"))


def test_branches_target_tables_agree_with_each_other(sem_run):
    r = sem_run / "results"
    branches = io.read_csv(r / "sem/branches.csv")
    coordination = io.read_csv(r / "figures/fig2/panel_f_coordination.csv")
    penetrations = io.read_csv(r / "sem/penetrations.csv")
    cell_branches = io.read_csv(r / "sem/cell_branches.csv")
    bonds = io.read_csv(r / "sem/bonds.csv")
    assert len(coordination) >= 2
    assert (coordination.z >= 0).all() and (coordination.z < len(coordination)).all()
    pd.testing.assert_frame_equal(coordination, branches[["branch", "cells", "z"]])
    z = penetrations.groupby("branch").size().reindex(branches.branch, fill_value=0).to_numpy()
    np.testing.assert_array_equal(z, branches.z)  # z = the hulls each branch enters
    sizes = cell_branches.groupby("branch").size()
    np.testing.assert_array_equal(sizes.loc[branches.branch].to_numpy(), branches.cells)
    assert bonds.child.is_unique and len(bonds) == len(cell_branches) - cell_branches.branch.nunique()
    chosen = select_figure_branches(penetrations, branches, 20.0)
    assert {"target", "partner"} <= set(chosen.role)
    for name in chosen.mesh:
        mesh = trimesh.load(r / "sem/meshes" / name)
        assert mesh.is_watertight and mesh.volume > 0
    assert set(BondModel.load(r / "sem/bond_model.pkl").pair.features) >= {"ring_brightness", "truncated"}


LOOK_PANELS = [f"SEM looks: {m}" for m in ("cells", "bond precision", "bond recall", "branches")]


def test_quality_accuracy_and_paper_rows(sem_run):
    r = sem_run / "results"
    q = io.read_csv(r / "sem/quality.csv")
    assert q.replicate.tolist() == [0, 1] and q.ap50.between(0, 1).all() and q.ari.between(-1, 1).all()
    assert (q.appearance == "bright_walls on dark resin (detected)").all()
    rows = io.read_csv(r / "paper_rows/sem.csv")
    assert rows.key.tolist() == ["fig2f_n_branches", "fig2f_mean_z", "fig2f_share_z2", "fig2f_all_z1"]
    assert (rows.input == "synthetic").all() and rows.rule.str.len().gt(0).all()
    acc = io.read_csv(r / "accuracy/sem.csv")
    assert list(dict.fromkeys(acc.panel)) == ["segmentation", *LOOK_PANELS]
    seg = acc[acc.panel == "segmentation"]
    assert seg.knob_value.tolist() == [0.5, 1.0] and seg.is_default.tolist() == [True, False]
    # the smoke config's two appearances and one artefact of config.yaml (alone: no "all" row)
    looks = ("bright_walls on dark resin", "filled on bright resin")
    knobs = [*(f"appearance: {look} (voxel um)" for look in looks)]
    knobs.append("artefact: lateral drift (step sd, um per slice)")
    for panel in LOOK_PANELS:
        rows = acc[acc.panel == panel]
        assert rows.knob.tolist() == knobs and rows.is_default.tolist() == [True, False, False]
        assert rows.knob_value.tolist() == [0.5, 0.5, 0.05]
        assert rows.error.between(0, 1).all()  # every look segmented (no failure at smoke scale)
    # one stack per look: the four metrics of a look share its note and cost
    looks = acc[acc.panel != "segmentation"].groupby("knob", sort=False)
    assert (looks.note.nunique() == 1).all() and (looks.cost.nunique() == 1).all()
    notes = acc[acc.panel == "SEM looks: cells"].note.tolist()
    assert "detected filled on bright resin" in notes[1] and "detected bright_walls on dark resin" in notes[2]
    # the default look's stack is the default voxel size's stack: scored once
    default = acc[acc.is_default & (acc.panel == "SEM looks: branches")]
    assert default.error.item() == pytest.approx(seg.error.iloc[0], abs=0)


def _outputs(folder):
    """Every output under ``folder``: files, Zarr stores and the meshes folder (not their insides)."""
    for p in sorted(folder.iterdir()):
        if p.name.endswith(".provenance.json"):
            continue
        if p.is_dir() and p.suffix != ".zarr" and p.name != "meshes":
            yield from _outputs(p)
        else:
            yield p


def test_every_sem_output_has_provenance_and_no_wall_time_column(sem_run):
    r = sem_run / "results"
    outputs = [*_outputs(r / "sem"), r / "figures/fig2/panel_f_coordination.csv", r / "paper_rows/sem.csv",
               r / "accuracy/sem.csv"]
    assert {"labels.zarr", "meshes", "labels.tif", "cell_slices.png", "bond_model.pkl", "image.zarr",
            "true_labels.zarr", "true_cells.csv", "penetrations.csv"} <= {p.name for p in outputs}
    assert [str(p.relative_to(r)) for p in outputs if not io.provenance_path(p).is_file()] == []
    for table in [p for p in outputs if p.suffix == ".csv" and p.parent.name != "accuracy"]:
        columns = pd.read_csv(table, nrows=0).columns
        assert not [c for c in columns if "second" in c or "wall" in c], table
    prov = json.loads(io.provenance_path(r / "sem/labels.zarr").read_text())
    assert prov["seed"] is not None and prov["parameters"]["max_in_memory_voxels"] >= 0
    assert prov["appearance"]["walls"] == "bright_walls" and prov["appearance"]["source"] == "detected"
    assert prov["preflight"]["shape"] == [64, 64, 64] and prov["preflight"]["warnings"] == []
    for made_from_the_stack in ("sem/bonds.csv", "sem/meshes", "paper_rows/sem.csv"):
        assert io.read_provenance(r / made_from_the_stack)["appearance"]["resin"] == "dark"
    assert io.read_provenance(r / "sem/bond_model.pkl")["appearance"]["walls"] == "bright_walls"
    assert io.read_provenance(r / "sem/synthetic/true_cells.csv")["look"]["artefacts"]["knife_marks"] == 0
    branches_prov = json.loads(io.provenance_path(r / "sem/branches.csv").read_text())
    assert branches_prov["seed"] is None  # branches draw no random numbers: a seed change keeps them


def test_a_key_reruns_exactly_the_steps_that_read_it(sem_run):
    (sem_run / "geometry.yaml").write_text("sem:\n  penetration_tol_um: 0.3\n")
    assert planned_jobs(sem_run, *TARGETS, *SMOKE, "geometry.yaml") == {
        "sem_branches": 1, "sem_paper_rows": 1, "sem_quality_stack": 2, "sem_quality": 1, "sem_accuracy": 1}
    (sem_run / "input.yaml").write_text("sem:\n  max_in_memory_voxels: 1.0e+12\n")
    assert planned_jobs(sem_run, "sem_cells", "sem_branches", *SMOKE, "input.yaml") == {
        "sem_cells": 1, "sem_branches": 1}
    # the input's look: its segmentation, and the calibration stacks' (segmented as the input is),
    # whose model the synthetic input's quality stacks share
    (sem_run / "look.yaml").write_text("sem:\n  appearance: bright_walls\n  resin: dark\n")
    assert planned_jobs(sem_run, *TARGETS, *SMOKE, "look.yaml") == {
        "sem_cells": 1, "sem_calibrate": 1, "sem_branches": 1, "sem_paper_rows": 1, "sem_quality_stack": 2,
        "sem_quality": 1}
    (sem_run / "study.yaml").write_text("sem:\n  accuracy_appearances: [filled on dark resin]\n")
    assert planned_jobs(sem_run, *TARGETS, *SMOKE, "study.yaml") == {"sem_accuracy": 1}
    assert planned_jobs(sem_run, *TARGETS, *SMOKE) == {}


def test_same_rules_run_on_a_user_tiff_and_a_one_branch_stack(sem_run, tmp_path):
    """sem.input a TIFF (the smoke run's synthetic stack), in a fresh copy of the workflow,
    through the blockwise path (one block here, so the same numbers as in memory); then the same
    stack asked for branches so large that only one qualifies: its cells, bonds and branches are
    written, the coordination table is empty and says why in its provenance, and the paper rows
    say why they are not reproduced."""
    stack = read_stack(sem_run / "results/sem/synthetic/image.zarr")
    work = copy_workflow(tmp_path / "user")
    write_tiff(work / "user_stack.tif", stack.read(), stack.voxel_um)
    (work / "user.yaml").write_text("sem:\n  input: user_stack.tif\n  max_in_memory_voxels: 0\n")
    targets = ("sem_branches", "results/paper_rows/sem.csv")
    snakemake(work, *targets, *SMOKE, "user.yaml")
    assert not (work / "results/sem/synthetic").exists()  # no synthetic stack was made
    for table in ("figures/fig2/panel_f_coordination.csv", "sem/bonds.csv", "sem/cell_branches.csv"):
        got, want = (pd.read_csv(w / "results" / table) for w in (work, sem_run))
        pd.testing.assert_frame_equal(got, want, check_exact=False, rtol=1e-9)
    prov = json.loads(io.provenance_path(work / "results/sem/cells.csv").read_text())
    assert prov["stack"] == "user_stack.tif" and "user_stack.tif" in prov["inputs"]
    assert not list((work / "results/sem").glob(".sem-labels-*"))
    # the user stack's model is calibrated on the look sem_cells found; the quality stacks (the
    # synthetic look) get a model of their own
    assert set(io.read_provenance(work / "results/sem/bond_model.pkl")["inputs"]) == {
        "user_stack.tif", "results/sem/labels.zarr"}
    assert planned_jobs(work, "results/sem/quality.csv", *SMOKE, "user.yaml") == {
        "sem_quality_calibrate": 1, "sem_quality_stack": 2, "sem_quality": 1}

    largest = sorted(pd.read_csv(work / "results/sem/branches.csv").cells)[-2:]
    assert largest[0] < largest[1]
    (work / "one.yaml").write_text(f"sem:\n  min_branch_cells: {largest[1]}\n")
    rerun = planned_jobs(work, *targets, *SMOKE, "user.yaml", "one.yaml")
    assert rerun == {"sem_branches": 1, "sem_paper_rows": 1}
    snakemake(work, *targets, *SMOKE, "user.yaml", "one.yaml")
    r = work / "results"
    branches = io.read_csv(r / "sem/branches.csv")
    assert len(branches) == 1 and branches.z.isna().all()
    assert io.read_csv(r / "figures/fig2/panel_f_coordination.csv").empty
    assert io.read_csv(r / "sem/penetrations.csv").empty and len(io.read_csv(r / "sem/bonds.csv")) > 0
    note = json.loads(io.provenance_path(r / "figures/fig2/panel_f_coordination.csv").read_text())["note"]
    assert "coordination numbers need at least 2 branches" in note
    assert "sem_branches: coordination numbers need at least 2" in (r / "logs/sem_branches.log").read_text()
    rows = io.read_csv(r / "paper_rows/sem.csv")
    assert rows.verdict.tolist()[1:] == ["not yet reproduced"] * 3 and float(rows.value[0]) == 1.0
