"""SEM stacks of snowflake-yeast clusters -> cells -> mother-daughter bonds -> branches ->
meshes, convex hulls, alpha shapes -> coordination numbers (Figure 2b, 2f). Lengths in um, arrays
in (z, y, x) order.

Modules: ``cluster`` (budding growth, fracture; numba kernels in ``kernels_spheroids``),
``render`` (the SBF-SEM look: appearances and artefacts), ``synthetic`` (stacks with ground
truth), ``stack_io`` (TIFF/HDF5/Zarr), ``preflight`` (what a stack is and shows, and a clear error
for one the chain cannot handle), ``appearance`` (which phase is the cells, whether walls show:
detected or configured), ``segment`` (cells in memory), ``blocks`` (cells of stacks larger than
memory), ``contacts`` (contact features), ``bonds`` (calibrated scores), ``branching`` (optimal
branching), ``chain`` (cells to branches, calibration), ``blockwise_chain`` (the same blockwise),
``block_jobs`` (the blockwise chain split into group jobs, with the same results),
``branches`` (surfaces, hulls, coordination), ``analysis`` (one stack end to end, in two stages;
the Figure 2b branch choice), ``quality`` and ``evaluation`` (scores against ground truth).

Example: a toy synthetic stack, a bond model calibrated on two others, and the chain in memory.

>>> from tangle.sem import (BranchGeometryParams, ChainParams, SegmentParams, analyse, calibrate,
...                         generate, toy_params)
>>> params = toy_params(side_um=28.0, voxel_um=0.5)
>>> chain = ChainParams(SegmentParams(marker_depth_um=0.5))
>>> model = calibrate([generate(params, seed=3, replicate=r, scene="train") for r in range(2)], chain)
>>> stack = generate(params, seed=3, replicate=0, scene="test")
>>> found = analyse(stack.image, stack.voxel_um, model, chain, BranchGeometryParams(min_branch_cells=3))
>>> found.coordinated, len(found.chain.shapes) > 0.8 * len(stack.cells), list(found.table.columns)[-1]
(True, True, 'z')
"""

from tangle.sem.analysis import (
    StackAnalysis,
    analyse,
    analyse_labels,
    coordination_summary,
    find_cells,
    penetration_table,
    select_entangled,
    select_figure_branches,
    with_coordination,
)
from tangle.sem.appearance import (
    APPEARANCES,
    RESIN_POLARITIES,
    Appearance,
    detect_appearance,
    orient,
    resolve_appearance,
)
from tangle.sem.block_jobs import (
    chain_from_groups,
    labels_from_groups,
    read_geometry_groups,
    write_cell_group,
    write_contact_group,
    write_geometry_group,
)
from tangle.sem.blocks import BlockPlan, BlockSegmentation, plan_blocks, segment_blockwise
from tangle.sem.blockwise_chain import chain_from_label_store, scan_contacts, scan_shapes
from tangle.sem.bonds import BondModel, fit_bond_model, optimal_bonds
from tangle.sem.branches import (
    BranchGeometry,
    BranchGeometryParams,
    branch_geometries,
    branch_geometries_from_crops,
    branch_table,
    coordination,
    mesh_name,
    penetration_matrix,
    surface,
    write_meshes,
)
from tangle.sem.branching import maximum_branching
from tangle.sem.chain import (
    ChainParams,
    ChainResult,
    SegmentationRecord,
    calibrate,
    chain_from_labels,
    run_chain,
)
from tangle.sem.cluster import Cells, ClusterParams, fracture, grow
from tangle.sem.contacts import DIRECTION_FEATURES, PAIR_FEATURES, cell_shapes, pair_features
from tangle.sem.evaluation import evaluate, true_branch_analysis
from tangle.sem.preflight import PreflightError, PreflightReport, preflight
from tangle.sem.quality import (
    adjusted_rand_index,
    average_precision,
    bond_scores,
    cell_scores,
    match_cells,
    partition_scores,
)
from tangle.sem.render import APPEARANCE_LEVELS, ArtefactParams, RenderParams, render_params
from tangle.sem.segment import Segmentation, SegmentParams, segment_cells
from tangle.sem.stack_io import (
    SUFFIXES,
    Stack,
    check_finite,
    create_zarr,
    read_stack,
    stack_format,
    write_hdf5,
    write_label_tiff,
    write_tiff,
)
from tangle.sem.synthetic import SyntheticParams, SyntheticStack, generate, generate_zarr, toy_params

__all__ = [
    "APPEARANCES",
    "APPEARANCE_LEVELS",
    "DIRECTION_FEATURES",
    "PAIR_FEATURES",
    "RESIN_POLARITIES",
    "SUFFIXES",
    "Appearance",
    "ArtefactParams",
    "BlockPlan",
    "BlockSegmentation",
    "BondModel",
    "BranchGeometry",
    "BranchGeometryParams",
    "Cells",
    "ChainParams",
    "ChainResult",
    "ClusterParams",
    "PreflightError",
    "PreflightReport",
    "RenderParams",
    "SegmentParams",
    "Segmentation",
    "SegmentationRecord",
    "Stack",
    "StackAnalysis",
    "SyntheticParams",
    "SyntheticStack",
    "adjusted_rand_index",
    "analyse",
    "analyse_labels",
    "average_precision",
    "bond_scores",
    "branch_geometries",
    "branch_geometries_from_crops",
    "branch_table",
    "calibrate",
    "cell_scores",
    "cell_shapes",
    "chain_from_label_store",
    "chain_from_labels",
    "check_finite",
    "coordination",
    "coordination_summary",
    "create_zarr",
    "detect_appearance",
    "evaluate",
    "find_cells",
    "fit_bond_model",
    "fracture",
    "generate",
    "generate_zarr",
    "grow",
    "match_cells",
    "maximum_branching",
    "mesh_name",
    "optimal_bonds",
    "orient",
    "pair_features",
    "partition_scores",
    "penetration_matrix",
    "penetration_table",
    "preflight",
    "read_stack",
    "render_params",
    "resolve_appearance",
    "run_chain",
    "scan_contacts",
    "scan_shapes",
    "segment_blockwise",
    "plan_blocks",
    "labels_from_groups",
    "chain_from_groups",
    "read_geometry_groups",
    "write_cell_group",
    "write_contact_group",
    "write_geometry_group",
    "segment_cells",
    "select_entangled",
    "select_figure_branches",
    "stack_format",
    "surface",
    "toy_params",
    "true_branch_analysis",
    "with_coordination",
    "write_hdf5",
    "write_label_tiff",
    "write_meshes",
    "write_tiff",
]
