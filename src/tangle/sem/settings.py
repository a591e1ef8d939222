"""The ``sem:`` config section as typed parameters (keys documented in config/README.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tangle.config import parameters_from
from tangle.sem.branches import BranchGeometryParams
from tangle.sem.chain import ChainParams
from tangle.sem.segment import SegmentParams
from tangle.sem.synthetic import SyntheticParams

SCENE_DEFAULT = "sem-default"
SCENE_CALIBRATION = "sem-calibration"
SCENE_QUALITY = "sem-quality"
SCENE_ACCURACY = "sem-accuracy"


@dataclass(frozen=True)
class SemSettings:
    """Every ``sem.*`` key (um, um^3, counts, voxels); see the schema for ranges."""

    input: str = "synthetic"
    dataset: str = ""
    voxel_um: tuple[float, ...] = ()
    side_um: float = 64.0
    synthetic_voxel_um: float = 0.25
    packing: float = 0.38
    branch_cells: float = 20.0
    cells_per_cluster: float = 150.0
    calibration_stacks: int = 4
    calibration_side_um: float = 48.0
    quality_stacks: int = 10
    accuracy_voxel_um: tuple[float, ...] = (0.25, 0.5, 0.75)
    accuracy_side_um: float = 40.0
    smooth_um: float = 0.2
    marker_depth_um: float = 0.8
    min_cell_volume_um3: float = 8.0
    max_foreground: float = 0.9
    reach_um: float = 0.75
    remesh_um: float = 1.0
    alpha_um: float = 3.0
    penetration_tol_um: float = 0.25
    min_branch_cells: int = 5
    figure_branch_cells: float = 20.0
    max_in_memory_voxels: float = 2.7e8

    def __post_init__(self):
        if not self.max_in_memory_voxels >= 0:
            raise ValueError(f"max_in_memory_voxels={self.max_in_memory_voxels} must be >= 0 voxels")
        if len(self.voxel_um) not in (0, 1, 3):
            raise ValueError(f"voxel_um={self.voxel_um} must have 0, 1 or 3 entries (um)")
        if not 1 <= self.figure_branch_cells <= 1e4:
            raise ValueError(f"figure_branch_cells={self.figure_branch_cells} must be in [1, 10000] cells")
        if not self.accuracy_voxel_um:
            raise ValueError("accuracy_voxel_um must list at least one voxel size (um)")
        # the parameter objects validate their own ranges
        self.chain()
        self.geometry()
        self.synthetic()

    @classmethod
    def from_config(cls, section: dict[str, Any]) -> SemSettings:
        return parameters_from(cls, section, section="sem")

    @property
    def synthetic_input(self) -> bool:
        return self.input == "synthetic"

    def synthetic(self, side_um: float | None = None, voxel_um: float | None = None) -> SyntheticParams:
        """Synthetic block parameters (default block unless ``side_um``/``voxel_um`` given)."""
        v = self.synthetic_voxel_um if voxel_um is None else voxel_um
        return SyntheticParams(
            side_um=self.side_um if side_um is None else side_um,
            voxel_um=(v, v, v),
            packing=self.packing,
            branch_cells=self.branch_cells,
            cells_per_cluster=self.cells_per_cluster,
        )

    def chain(self) -> ChainParams:
        segment = SegmentParams(
            smooth_um=self.smooth_um,
            marker_depth_um=self.marker_depth_um,
            min_cell_volume_um3=self.min_cell_volume_um3,
            max_foreground=self.max_foreground,
        )
        return ChainParams(segment, self.reach_um)

    def geometry(self) -> BranchGeometryParams:
        return BranchGeometryParams(
            remesh_um=self.remesh_um,
            alpha_um=self.alpha_um,
            penetration_tol_um=self.penetration_tol_um,
            min_branch_cells=self.min_branch_cells,
        )
