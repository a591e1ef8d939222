"""The SEM part of the smoke workflow run: Figure 2 panels, meshes, quality, paper rows, and the
same rules on a user's TIFF stack."""

import numpy as np
import pandas as pd
import pytest
import trimesh
from workflow_helpers import copy_workflow, snakemake

from tangle.sem.bonds import BondModel
from tangle.sem.stack_io import read_stack, write_tiff

pytestmark = pytest.mark.workflow


def test_fig2_outputs(smoke_run):
    r = smoke_run / "results"
    for ext in ("png", "pdf"):
        assert (r / "figures" / f"fig2.{ext}").stat().st_size > 10_000
    z = pd.read_csv(r / "figures/fig2/panel_f_coordination.csv")
    assert len(z) >= 2 and (z.z >= 0).all() and (z.z < len(z)).all()
    sel = pd.read_csv(r / "figures/fig2/panel_b_branches.csv")
    assert {"target", "partner"} <= set(sel.role)
    for name in sel.mesh:
        mesh = trimesh.load(r / "sem/meshes" / name)
        assert mesh.is_watertight and mesh.volume > 0
    q = pd.read_csv(r / "sem/quality.csv")
    assert len(q) == 2 and q.ap50.between(0, 1).all() and q.ari.between(-1, 1).all()
    rows = pd.read_csv(r / "paper_rows/sem.csv")
    assert set(rows.key) == {"fig2f_n_branches", "fig2f_mean_z", "fig2f_share_z2", "fig2f_all_z1"}
    assert (rows.input == "synthetic").all()
    acc = pd.read_csv(r / "accuracy/sem.csv")
    assert set(acc.panel) == {"segmentation"} and acc.is_default.sum() == 1
    model = BondModel.load(r / "sem/bond_model.pkl")
    assert set(model.pair.features) >= {"ring_brightness", "truncated"}


def test_same_rules_run_on_a_user_tiff(smoke_run, tmp_path):
    """Point sem.input at a TIFF (the smoke run's synthetic stack written as TIFF), in a fresh
    copy of the workflow, through the blockwise path (one block here, so the same numbers)."""
    stack = read_stack(smoke_run / "results/sem/synthetic/image.zarr")
    work = copy_workflow(tmp_path / "user")
    write_tiff(work / "user_stack.tif", stack.read(), stack.voxel_um)
    # numbers need a config file: --config passes nested values as strings
    (work / "user.yaml").write_text("sem:\n  input: user_stack.tif\n  max_in_memory_voxels: 0\n")
    snakemake(
        work,
        "results/figures/fig2/panel_f_coordination.csv",
        "--cores",
        "2",
        "--configfile",
        "config/smoke.yaml",
        "user.yaml",
    )
    assert not (work / "results/sem/synthetic").exists()  # no synthetic stack was made
    z = pd.read_csv(work / "results/figures/fig2/panel_f_coordination.csv")
    assert len(z) >= 2
    in_memory = pd.read_csv(smoke_run / "results/figures/fig2/panel_f_coordination.csv")
    pd.testing.assert_frame_equal(z, in_memory)
    assert not list((work / "results/sem").glob(".sem-labels-*"))  # the label Zarr is removed
    prov = (work / "results/figures/fig2/panel_f_coordination.csv.provenance.json").read_text()
    assert "user_stack.tif" in prov
    np.testing.assert_allclose(read_stack(work / "user_stack.tif").voxel_um, stack.voxel_um)
