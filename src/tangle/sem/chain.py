"""The SEM chain on one stack: cells -> contacts -> scored bonds -> branches, and calibration of
the bond model on synthetic stacks with ground truth."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from tangle.sem.bonds import BondModel, branches, fit_bond_model, optimal_bonds
from tangle.sem.contacts import cell_shapes, contacts, pair_features, with_ring_brightness
from tangle.sem.quality import match_cells, pair_truth
from tangle.sem.segment import SegmentParams, check_voxel, segment_cells
from tangle.sem.synthetic import SyntheticStack


@dataclass(frozen=True)
class ChainParams:
    """Segmentation knobs plus the contact reach (um) used to find candidate bonds."""

    segment: SegmentParams = field(default_factory=SegmentParams)
    reach_um: float = 0.75

    def __post_init__(self):
        if not 0.0 < self.reach_um <= 5.0:
            raise ValueError(f"reach_um={self.reach_um} must be in (0, 5] um")


@dataclass
class ChainResult:
    """Cell labels, cell shapes, contacts with features, chosen bonds, branch per cell
    (index = label - 1) and the branch label volume (branch + 1, 0 = resin; None on the blockwise
    path, whose labels are a Zarr array)."""

    labels: np.ndarray
    shapes: pd.DataFrame
    pairs: pd.DataFrame
    bonds: pd.DataFrame
    branch: np.ndarray
    branch_labels: np.ndarray | None


def candidate_pairs(image: np.ndarray, voxel_um, params: ChainParams, seed: int = 0):
    """Cells, their shapes and every contact with its features."""
    voxel = check_voxel(voxel_um)
    seg = segment_cells(image, voxel, params.segment, seed)
    shapes = cell_shapes(seg.labels, voxel)
    table = contacts(seg.labels, seg.smooth, seg.high, voxel, params.reach_um)
    table = with_ring_brightness(table, shapes, seg.smooth, voxel, seg.high)
    return seg.labels, shapes, pair_features(table, shapes)


def run_chain(
    image: np.ndarray, voxel_um, model: BondModel, params: ChainParams, seed: int = 0
) -> ChainResult:
    """Segment ``image`` and decide bonds and branches with the calibrated ``model``."""
    labels, shapes, pairs = candidate_pairs(image, voxel_um, params, seed)
    bonds = optimal_bonds(model.edge_weights(pairs))
    branch = branches(len(shapes), bonds)
    lut = np.concatenate([[0], branch + 1]).astype(np.int32)
    return ChainResult(labels, shapes, pairs, bonds, branch, lut[labels])


def calibrate(stacks: list[SyntheticStack], params: ChainParams, l2: float = 1.0) -> BondModel:
    """Fit the bond model on the contacts of synthetic stacks, labelled by their ground truth."""
    if not stacks:
        raise ValueError("calibrate needs at least one synthetic stack")
    tables, bonded, a_mother = [], [], []
    for s in stacks:
        labels, _, pairs = candidate_pairs(s.image, s.voxel_um, params)
        b, am = pair_truth(pairs, match_cells(s.labels, labels), s.bonds)
        tables.append(pairs)
        bonded.append(b)
        a_mother.append(am)
    return fit_bond_model(
        pd.concat(tables, ignore_index=True), np.concatenate(bonded), np.concatenate(a_mother), l2
    )
