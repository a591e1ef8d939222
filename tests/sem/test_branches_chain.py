"""Branch surfaces, hull penetration and coordination; the chain end to end on toy stacks."""

import pickle

import numpy as np
import pandas as pd
import pytest
import trimesh

from tangle.geometry.bodies import Body
from tangle.sem.analysis import (
    coordination_summary,
    penetration_table,
    select_entangled,
    select_figure_branches,
    with_coordination,
)
from tangle.sem.bonds import branches
from tangle.sem.branches import (
    CACHED_MESH_PROPERTIES,
    BranchGeometryParams,
    branch_geometries,
    branch_table,
    cache_mesh_properties,
    coordination,
    surface,
    write_meshes,
)
from tangle.sem.chain import ChainParams, calibrate, run_chain
from tangle.sem.evaluation import evaluate
from tangle.sem.quality import match_cells, partition_scores
from tangle.sem.segment import SegmentParams


def test_sphere_surface_is_watertight_with_the_right_volume():
    voxel = np.array([0.2, 0.25, 0.3])  # anisotropic
    g = np.stack(np.meshgrid(*[voxel[k] * np.arange(60) for k in range(3)], indexing="ij"), -1)
    mask = np.linalg.norm(g - 7.5, axis=-1) < 5.0
    for remesh in (0.25, 1.0):
        mesh = surface(mask, voxel, remesh)
        assert mesh.is_watertight
        assert mesh.volume == pytest.approx(4 / 3 * np.pi * 5.0**3, rel=0.06)
        centre = np.asarray(mesh.vertices).mean(0)
        np.testing.assert_allclose(centre, 7.5, atol=0.2)
    assert len(surface(mask, voxel, 1.0).vertices) < len(surface(mask, voxel, 0.25).vertices) / 4


def _u_and_bar():
    """Branch 1: a U open towards +x; branch 2: a bar through the U's opening; branch 3 far away."""
    lab = np.zeros((40, 40, 60), np.int32)
    lab[10:30, 5:10, 5:35] = 1  # left arm
    lab[10:30, 30:35, 5:35] = 1  # right arm
    lab[10:30, 5:35, 5:10] = 1  # bottom
    lab[17:23, 15:25, 15:45] = 2  # bar inside the U's hull, not touching it
    lab[5:10, 5:10, 50:58] = 3
    return lab


def test_coordination_counts_hull_penetration():
    lab = _u_and_bar()
    geoms = branch_geometries(
        lab, np.array([3, 3, 3]), 0.5, BranchGeometryParams(remesh_um=0.5, min_branch_cells=1)
    )
    assert [g.branch for g in geoms] == [0, 1, 2]
    z = coordination(geoms, 0.25)
    # the bar enters the U's hull; the U does not enter the bar's hull (the bar is its own hull)
    np.testing.assert_array_equal(z, [0, 1, 0])
    assert coordination_summary(z)["share_z1"] == pytest.approx(1 / 3)
    assert all(g.mesh.is_watertight for g in geoms)
    assert geoms[0].hull.volume > geoms[0].mesh.volume * 1.5
    found = with_coordination(None, geoms, BranchGeometryParams(min_branch_cells=1))
    assert found.coordinated and found.table.z.tolist() == [0, 1, 0]
    pen = penetration_table(found)
    assert pen.to_dict("records") == [{"branch": 1, "hull_of": 0}]  # the bar enters the U's hull
    with pytest.raises(ValueError, match="each other's convex hulls"):
        select_figure_branches(pen, found.table, 20.0)


def test_fewer_than_two_branches_have_no_coordination_numbers():
    lab = _u_and_bar()
    lab[lab != 1] = 0
    params = BranchGeometryParams(remesh_um=0.5, min_branch_cells=1)
    geoms = branch_geometries(lab, np.array([3]), 0.5, params)
    found = with_coordination(None, geoms, BranchGeometryParams(min_branch_cells=1))
    assert not found.coordinated and len(found.table) == 1 and found.table.z.isna().all()
    assert penetration_table(found).empty and list(penetration_table(found)) == ["branch", "hull_of"]
    assert branch_table([], None).empty
    summary = coordination_summary(np.array([]))
    assert summary["branches"] == 0 and np.isnan(summary["mean_z"])


def test_meshes_are_written_in_xyz_order(tmp_path):
    lab = _u_and_bar()
    geoms = branch_geometries(
        lab,
        np.array([3, 3, 3]),
        (0.5, 0.5, 1.0),
        BranchGeometryParams(remesh_um=0.5, min_branch_cells=1),
    )
    paths = write_meshes(geoms, tmp_path)
    mesh = trimesh.load(paths[1])
    assert mesh.is_watertight and mesh.volume > 0
    # the bar spans 30 voxels of 1.0 um along x (array axis 2) -> the first PLY coordinate
    extent = mesh.vertices.max(0) - mesh.vertices.min(0)
    assert extent[0] == pytest.approx(30.0, abs=1.1)
    assert extent[2] == pytest.approx(3.0, abs=0.6)
    # the engine reads the PLY as a rigid body of the same volume
    body = Body.from_mesh(paths[1], spacing=0.5)
    assert body.solid.volume == pytest.approx(mesh.volume, rel=0.1)


def test_cached_mesh_properties_travel_in_small_pickles_and_are_not_recomputed():
    """The group jobs' pickled geometries carry the table's surface properties and the hull, not
    trimesh's intermediates: read back, the properties equal a fresh mesh's without recomputing
    (the cache gains no entry), and a pickle is under twice its bare vertices, faces and hull."""
    geoms = branch_geometries(_u_and_bar(), np.array([3, 3, 3]), (0.5, 0.5, 1.0),
                              BranchGeometryParams(remesh_um=0.5, min_branch_cells=1))
    cache_mesh_properties(geoms)
    for g in geoms:
        back = pickle.loads(pickle.dumps(g))
        fresh = trimesh.Trimesh(np.asarray(g.mesh.vertices), np.asarray(g.mesh.faces), process=False)
        assert back.mesh.volume == fresh.volume and back.mesh.area == fresh.area
        assert back.mesh.is_watertight == fresh.is_watertight
        np.testing.assert_array_equal(back.mesh.convex_hull.vertices, fresh.convex_hull.vertices)
        assert set(back.mesh._cache.cache) <= set(CACHED_MESH_PROPERTIES)
        bare = pickle.dumps((np.asarray(g.mesh.vertices), np.asarray(g.mesh.faces), g.hull))
        assert len(pickle.dumps(g)) < 2 * len(bare)


def test_chain_beats_trivial_partitions(toy_stack, toy_training):
    """Calibrated on two toy stacks, the chain recovers cells and bonds well and the branch
    partition far better than "every touching pair is bonded" or "no bonds"."""
    params = ChainParams(SegmentParams(marker_depth_um=0.5))
    model = calibrate(toy_training, params)
    result = run_chain(toy_stack.image, toy_stack.voxel_um, model, params)
    assert result.bonds.child.is_unique
    assert result.branch_labels.max() == result.branch.max() + 1
    row = evaluate(toy_stack, model, params, BranchGeometryParams(min_branch_cells=3))
    assert row["ap50"] > 0.9
    assert row["bond_precision"] > 0.75 and row["bond_recall"] > 0.7
    match = match_cells(toy_stack.labels, result.labels)
    touching = result.pairs[result.pairs.direct_area_um2 > 0]
    all_bonded = branches(len(result.shapes), pd.DataFrame({"mother": touching.a, "child": touching.b}))
    no_bonds = np.arange(len(result.shapes))
    min_vox = int(np.ceil(params.segment.min_cell_volume_um3 / np.prod(toy_stack.voxel_um)))
    base_all = partition_scores(toy_stack.cells, toy_stack.bonds, match, all_bonded, min_vox)
    base_none = partition_scores(toy_stack.cells, toy_stack.bonds, match, no_bonds, min_vox)
    assert row["ari"] > max(base_all["ari"], base_none["ari"]) + 0.3
    assert row["branches_exact_share"] > base_none["branches_exact_share"]
    assert row["branches_exact_share"] > base_all["branches_exact_share"] + 0.2
    # the same inputs give the same result
    again = run_chain(toy_stack.image, toy_stack.voxel_um, model, params)
    np.testing.assert_array_equal(again.branch_labels, result.branch_labels)


def test_figure_branches_are_entangled_and_of_typical_size():
    """Mutual hull penetration decides who may be chosen; among those, sizes near the asked size
    (20 cells) win, so the 80-cell branch (a merge of several) is passed over."""
    cells = np.array([80, 20, 20, 23, 5, 18])
    p = np.zeros((6, 6), dtype=bool)
    for a, b in ((0, 1), (0, 2), (1, 2), (2, 3), (1, 3), (4, 5)):
        p[a, b] = p[b, a] = True
    p[0, 3] = True  # one way only: not mutual
    rows = select_entangled(p, cells, 20.0)
    assert {rows[0][0], rows[1][0]} == {1, 2}
    assert rows[2] == (3, "third")  # enters and is entered by both 1 and 2; 0 is larger
    # without a branch mutual with both, the third is the target's mutual neighbour nearest the median
    q = p.copy()
    q[3, :] = q[:, 3] = False
    rows = select_entangled(q, cells, 20.0)
    assert {rows[0][0], rows[1][0]} == {1, 2} and rows[2] == (0, "third")
    # asked for large branches, the merge is the target's partner
    assert 0 in {r for r, _ in select_entangled(p, cells, 80.0)[:2]}


def test_figure_branches_from_the_tables_use_branch_ids():
    """select_figure_branches reads the penetration and branch tables (branch ids, not row
    positions) and gives the same choice as select_entangled on the matrix."""
    cells = np.array([80, 20, 20, 23, 5, 18])
    ids = np.array([3, 10, 11, 12, 40, 41])
    p = np.zeros((6, 6), dtype=bool)
    for a, b in ((0, 1), (0, 2), (1, 2), (2, 3), (1, 3), (4, 5)):
        p[a, b] = p[b, a] = True
    i, j = np.nonzero(p)
    pen = pd.DataFrame({"branch": ids[i], "hull_of": ids[j]})
    branch_rows = pd.DataFrame({"branch": ids, "cells": cells})
    got = select_figure_branches(pen, branch_rows, 20.0)
    want = select_entangled(p, cells, 20.0)
    assert got.branch.tolist() == [int(ids[k]) for k, _ in want]
    assert got.role.tolist() == ["target", "partner", "third"]
    assert got.mesh.tolist() == [f"branch_{b:04d}.ply" for b in got.branch]
    with pytest.raises(ValueError, match="lacks"):
        select_figure_branches(pen.assign(branch=pen.branch + 1000), branch_rows, 20.0)
    with pytest.raises(ValueError, match="size_cells"):
        select_figure_branches(pen, branch_rows, 0.0)
