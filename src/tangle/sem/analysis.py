"""Whole-stack analyses used by the workflow: branches and coordination numbers of one stack, the
branches rendered in Figure 2b, and quality against synthetic ground truth (Figure 2 note and the
``segmentation`` accuracy panel)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tangle.sem.bonds import BondModel
from tangle.sem.branches import (
    BranchGeometry,
    BranchGeometryParams,
    branch_geometries,
    branch_table,
    coordination,
    penetration_matrix,
)
from tangle.sem.chain import ChainParams, ChainResult, run_chain
from tangle.sem.quality import bond_scores, cell_scores, match_cells, partition_scores
from tangle.sem.synthetic import SyntheticStack


@dataclass
class StackAnalysis:
    """Chain result, geometry of the kept branches, and the per-branch table (with ``z``)."""

    chain: ChainResult
    geoms: list[BranchGeometry]
    table: pd.DataFrame


def analyse(
    image: np.ndarray,
    voxel_um,
    model: BondModel,
    chain: ChainParams,
    geometry: BranchGeometryParams,
    seed: int = 0,
) -> StackAnalysis:
    """Cells, bonds, branches, branch geometry and coordination numbers of one stack."""
    result = run_chain(image, voxel_um, model, chain, seed)
    cells_per_branch = np.bincount(result.branch, minlength=int(result.branch.max()) + 1)
    geoms = branch_geometries(result.branch_labels, cells_per_branch, voxel_um, geometry)
    return with_coordination(result, geoms, geometry)


def with_coordination(result: ChainResult, geoms: list[BranchGeometry],
                      geometry: BranchGeometryParams) -> StackAnalysis:
    """The chain's result with its branch geometries and their coordination numbers (at least two
    branches of ``geometry.min_branch_cells`` cells, else a ValueError saying so)."""
    if len(geoms) < 2:
        raise ValueError(
            f"only {len(geoms)} branch(es) with >= {geometry.min_branch_cells} cells "
            "found: coordination numbers need at least two"
        )
    z = coordination(geoms, geometry.penetration_tol_um)
    return StackAnalysis(result, geoms, branch_table(geoms, z))


def true_branch_analysis(stack: SyntheticStack, geometry: BranchGeometryParams):
    """Geometry and coordination numbers of the ground-truth branches of a synthetic stack."""
    lut = np.zeros(int(stack.cells.label.max()) + 1, dtype=np.int32)
    lut[stack.cells.label.to_numpy()] = stack.cells.branch.to_numpy() + 1
    cells_per_branch = np.bincount(stack.cells.branch)
    geoms = branch_geometries(lut[stack.labels], cells_per_branch, stack.voxel_um, geometry)
    return geoms, coordination(geoms, geometry.penetration_tol_um)


def entangled_selection(geoms: list[BranchGeometry], tol_um: float, size_cells: float) -> pd.DataFrame:
    """The branches of Figure 2b (:func:`select_entangled` over the branches' hull penetrations).
    Columns ``branch``, ``role`` (target, partner, third)."""
    cells = np.array([g.cells for g in geoms])
    chosen = select_entangled(penetration_matrix(geoms, tol_um), cells, size_cells)
    return pd.DataFrame([(geoms[k].branch, role) for k, role in chosen], columns=["branch", "role"])


def select_entangled(penetrates: np.ndarray, cells: np.ndarray, size_cells: float) -> list[tuple[int, str]]:
    """Indices and roles of Figure 2b's branches: a target and a partner that enter each other's
    hulls, and a third that enters, and is entered by, both where one exists (else the target).
    Among the candidates the branches closest to ``size_cells`` cells are taken (the paper's
    entangled branches had about 20), so a branch merged by wrong bonds is not preferred for
    being large."""
    mutual = penetrates & penetrates.T
    if not mutual.any():
        raise ValueError("no two branches enter each other's convex hulls: nothing to render")
    off = np.abs(cells - size_cells).astype(np.float64)
    score = np.where(mutual, -(off[:, None] + off[None, :]), -np.inf)
    i, j = np.unravel_index(int(np.argmax(score)), score.shape)
    rows = [(int(i), "target"), (int(j), "partner")]
    for cand in (mutual[i] & mutual[j], mutual[i].copy()):
        cand[[i, j]] = False
        if cand.any():
            rows.append((int(np.argmin(np.where(cand, off, np.inf))), "third"))
            break
    return rows


def coordination_summary(z: np.ndarray) -> dict:
    """Count, mean, sample sd, and shares with z >= 1 and z >= 2."""
    z = np.asarray(z, dtype=np.float64)
    return {
        "branches": int(z.size),
        "mean_z": float(z.mean()),
        "sd_z": float(z.std(ddof=1)) if z.size > 1 else float("nan"),
        "share_z1": float(np.mean(z >= 1)),
        "share_z2": float(np.mean(z >= 2)),
    }


def evaluate(
    stack: SyntheticStack, model: BondModel, chain: ChainParams, geometry: BranchGeometryParams
) -> dict:
    """Quality of the chain on one synthetic stack: cells, bonds, partition, coordination
    (recovered z of the predicted branch holding most of each true branch's cells), wall time."""
    t0 = time.perf_counter()
    found = analyse(stack.image, stack.voxel_um, model, chain, geometry)
    seconds = time.perf_counter() - t0
    res = found.chain
    match = match_cells(stack.labels, res.labels)
    min_vox = int(np.ceil(chain.segment.min_cell_volume_um3 / float(np.prod(stack.voxel_um))))
    row = {
        "seconds": seconds,
        "voxels": int(stack.image.size),
        "voxel_um": float(stack.voxel_um[0]),
    }
    row.update(cell_scores(stack.labels, res.labels, min_vox))
    row.update(bond_scores(res.bonds, match, stack.cells, stack.bonds, min_vox))
    row.update(partition_scores(stack.cells, stack.bonds, match, res.branch, min_vox))
    true_geoms, true_z = true_branch_analysis(stack, geometry)
    pred_z = dict(zip(found.table.branch, found.table.z, strict=True))
    good = match[match.iou > 0.5]
    pred_branch_of = dict(zip(good.true_label, res.branch[good.label.to_numpy() - 1], strict=True))
    diffs = []
    for g, zt in zip(true_geoms, true_z, strict=True):
        labels = stack.cells.label[stack.cells.branch == g.branch]
        hits = [pred_branch_of[lab] for lab in labels if lab in pred_branch_of]
        if not hits:
            diffs.append(np.inf)
            continue
        pb = int(np.bincount(hits).argmax())
        diffs.append(abs(pred_z[pb] - zt) if pb in pred_z else np.inf)
    diffs = np.asarray(diffs, dtype=np.float64)
    row.update(
        {
            "z_true_mean": float(np.mean(true_z)),
            "z_pred_mean": float(found.table.z.mean()),
            "z_within_one_share": float(np.mean(diffs <= 1)),
            "branches_analysed_true": len(true_geoms),
            "branches_analysed_pred": len(found.geoms),
            "partition_exact": bool(row["branches_exact_share"] == 1.0),
        }
    )
    return row
