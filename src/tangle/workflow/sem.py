"""The workflow's SEM area (Figure 2b, 2f data; quality against ground truth; the segmentation
accuracy panel; Figure 2f paper rows): its config object, steps and table builders, on the domain
package :mod:`tangle.sem`.

Steps (rule ``sem_<step>``, script ``workflow/scripts/sem_<step>.py``):

- ``synthetic_stack``: the default synthetic stack and its ground truth (synthetic input only),
  in the configured synthetic look (``synthetic_appearance``, ``synthetic_resin``, ``artefacts``);
- ``cells``: the preflight (:func:`tangle.sem.preflight`: a stack the chain cannot handle stops
  here, before any output), then the input's cells: a Zarr label volume with the segmentation
  record (appearance included), a TIFF export for napari and Fiji, the per-cell table, and a PNG
  of orthogonal slices with label outlines;
- ``calibrate``: the bond model, fitted on clean synthetic stacks of the input's look (for a user
  stack the appearance its segmentation used, read from the label volume; for the synthetic input
  its configured look) at the input's voxel size;
- ``quality_calibrate`` (user input only): the same on the synthetic look at the synthetic voxel
  size, for the quality stacks;
- ``branches``: contacts, bonds, branches, their meshes, hull penetrations and coordination
  numbers (Figure 2f's table); a stack with fewer than two branches gets its bonds and branches,
  and an empty coordination table whose provenance says why;
- ``quality_stack`` (one per synthetic quality stack) and ``quality``: the chain (appearance
  detected) scored against ground truth on stacks of the synthetic look;
- ``accuracy``: branch partition error and cost against voxel size; cell AP@0.5, bond precision
  and recall and branch ARI per appearance and per SBF-SEM artefact;
- ``paper_rows``: the Figure 2f rows;
- ``plan``: the jobs, memory and projected time of the blockwise chain (:mod:`tangle.sem.job_plan`).

With ``block_jobs`` > 1 the blockwise chain of ``cells`` and ``branches`` fans out
(:mod:`tangle.sem.block_jobs`): ``cells_plan`` (preflight and block plan), ``cells_group`` (one
per group of blocks), then ``cells`` merges; ``contacts_group`` (per group), ``bonds`` (the merge:
contacts, bud-scar rings, bonds, branches), ``geometry_group`` (per group of branches), then
``branches`` writes the tables; the results equal the one-job chain's byte for byte.

:attr:`SemConfig.STEPS` lists the keys each reads. The choice of Figure 2b's branches belongs
to the confinement area, which calls :func:`tangle.sem.select_figure_branches` on this area's
branch and penetration tables.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
import pandas as pd
import zarr

from tangle import io
from tangle.config import AreaConfig, Step
from tangle.paper import Reproduced, input_kind, judge, not_reproduced
from tangle.progress import track
from tangle.sem import (
    APPEARANCE_LEVELS,
    SUFFIXES,
    ArtefactParams,
    BondModel,
    BranchGeometryParams,
    ChainParams,
    PreflightReport,
    RenderParams,
    SegmentationRecord,
    SegmentParams,
    Stack,
    SyntheticParams,
    SyntheticStack,
    analyse_labels,
    calibrate,
    coordination_summary,
    create_zarr,
    evaluate,
    find_cells,
    generate,
    generate_zarr,
    penetration_table,
    preflight,
    read_stack,
    render_params,
    stack_format,
    write_label_tiff,
    write_meshes,
)
from tangle.sem.analysis import MIN_COORDINATED_BRANCHES, with_coordination
from tangle.sem.block_jobs import (
    cell_group_blocks,
    chain_from_groups,
    labels_from_groups,
    load_chain,
    load_plan,
    read_geometry_groups,
    save_chain,
    save_plan,
    write_cell_group,
    write_contact_group,
    write_geometry_group,
)
from tangle.sem.blocks import plan_blocks
from tangle.sem.job_plan import MEASURED, plan_stages, projected_wall_seconds, projection_table

log = logging.getLogger("tangle.sem")

SCENE_DEFAULT = "sem-default"
SCENE_CALIBRATION = "sem-calibration"
SCENE_QUALITY = "sem-quality"
SCENE_ACCURACY = "sem-accuracy"

_INPUT = ("input", "dataset", "voxel_um")
_SYNTHETIC = ("packing", "branch_cells", "cells_per_cluster")
_LOOK = ("synthetic_appearance", "synthetic_resin")
# segmentation knobs; the look of the input (appearance, resin) only where the input is segmented
_SEGMENT = ("smooth_um", "marker_depth_um", "min_cell_volume_um3", "max_foreground", "neck_ratio", "wall_um",
            "slice_gains")
_CHAIN = _SEGMENT + ("reach_um",)
_GEOMETRY = ("remesh_um", "alpha_um", "penetration_tol_um", "min_branch_cells")
# where the chain runs: in memory, blockwise in one job, or blockwise in block_jobs group jobs
_BLOCKS = ("max_in_memory_voxels", "block_jobs", "block_voxels")
# the artefact knobs that switch an artefact on (the others set its strength)
ARTEFACT_SWITCHES = {
    "slice_gain_sd": "artefact: slice gain jitter (sd of log gain)",
    "slice_offset_sd": "artefact: slice offset jitter (sd)",
    "lateral_drift_um": "artefact: lateral drift (step sd, um per slice)",
    "streaks_per_slice": "artefact: charging streaks (per slice)",
    "knife_marks": "artefact: knife marks (stripes)",
}
LOOK_METRICS = (
    ("ap50", "SEM looks: cells", "1 - cell AP at IoU 0.5"),
    ("bond_precision", "SEM looks: bond precision", "1 - bond precision"),
    ("bond_recall", "SEM looks: bond recall", "1 - bond recall"),
    ("ari", "SEM looks: branches", "1 - adjusted Rand index of the branch partition"),
)


def look_name(walls: str, resin: str) -> str:
    """The name of a look in ``sem.accuracy_appearances``, e.g. ``dark_walls on bright resin``."""
    return f"{walls} on {resin} resin"


LOOK_NAMES = {look_name(w, r): (w, r) for w, r in APPEARANCE_LEVELS}


@dataclass(frozen=True)
class SemConfig(AreaConfig):
    """Every key of the ``sem`` config section (units and meaning in config/README.md)."""

    SECTION = "sem"
    STEPS = {
        "synthetic_stack": Step(("side_um", "synthetic_voxel_um", *_SYNTHETIC, *_LOOK, "artefacts"),
                                seeded=True),
        "cells": Step((*_INPUT, *_SEGMENT, "appearance", "resin", "cell_volume_um3", *_BLOCKS), seeded=True),
        "cells_plan": Step((*_INPUT, *_SEGMENT, "appearance", "resin", "cell_volume_um3", "block_voxels"),
                           seeded=True),
        "cells_group": Step((*_INPUT, *_SEGMENT, "appearance", "resin", "block_jobs")),
        "contacts_group": Step((*_INPUT, "reach_um", "block_voxels", "block_jobs")),
        "bonds": Step((*_INPUT, "block_voxels")),
        "geometry_group": Step(("block_jobs", *_GEOMETRY)),
        "calibrate": Step((*_INPUT, "calibration_stacks", "calibration_side_um", *_SYNTHETIC, *_CHAIN,
                           *_LOOK, "appearance", "resin"), seeded=True),
        "quality_calibrate": Step(("calibration_stacks", "calibration_side_um", "synthetic_voxel_um",
                                   *_SYNTHETIC, *_CHAIN, *_LOOK), seeded=True),
        "branches": Step((*_INPUT, "reach_um", *_BLOCKS, *_GEOMETRY)),
        "quality_stack": Step(("calibration_side_um", "synthetic_voxel_um", *_SYNTHETIC, *_CHAIN,
                               *_GEOMETRY, *_LOOK, "artefacts"), seeded=True),
        "quality": Step(("quality_stacks",)),
        "accuracy": Step(("accuracy_voxel_um", "accuracy_side_um", "synthetic_voxel_um",
                          "calibration_stacks", *_SYNTHETIC, *_CHAIN, *_GEOMETRY, *_LOOK, "artefacts",
                          "accuracy_appearances", "accuracy_artefacts"), seeded=True),
        "paper_rows": Step(("input", "min_branch_cells")),
        "plan": Step((*_INPUT, "side_um", "synthetic_voxel_um", *_BLOCKS, "plan_cores")),
    }

    input: str = "synthetic"
    dataset: str = ""
    voxel_um: tuple[float, ...] = ()
    appearance: str = "auto"
    resin: str = "auto"
    cell_volume_um3: float = 110.0
    side_um: float = 64.0
    synthetic_voxel_um: float = 0.25
    synthetic_appearance: str = "bright_walls"
    synthetic_resin: str = "dark"
    artefacts: ArtefactParams = field(default_factory=ArtefactParams)
    packing: float = 0.38
    branch_cells: float = 20.0
    cells_per_cluster: float = 150.0
    calibration_stacks: int = 4
    calibration_side_um: float = 48.0
    quality_stacks: int = 10
    accuracy_voxel_um: tuple[float, ...] = (0.25, 0.5, 0.75)
    accuracy_side_um: float = 40.0
    accuracy_appearances: tuple[str, ...] = tuple(LOOK_NAMES)
    accuracy_artefacts: ArtefactParams = field(default_factory=lambda: ArtefactParams(
        slice_gain_sd=0.05, slice_offset_sd=0.03, lateral_drift_um=0.05, streaks_per_slice=0.5,
        knife_marks=4))
    smooth_um: float = 0.2
    marker_depth_um: float = 0.8
    min_cell_volume_um3: float = 8.0
    max_foreground: float = 0.9
    neck_ratio: float = 0.85
    wall_um: float = 0.25
    slice_gains: str = "auto"
    reach_um: float = 0.75
    remesh_um: float = 1.0
    alpha_um: float = 3.0
    penetration_tol_um: float = 0.25
    min_branch_cells: int = 5
    max_in_memory_voxels: float = 2.7e8
    block_jobs: int = 1
    block_voxels: int = 192
    plan_cores: tuple[int, ...] = (16, 64, 256)

    def __post_init__(self):
        if not self.synthetic_input:
            suffix = Path(self.input).suffix.lower()
            if suffix not in SUFFIXES:
                raise ValueError(f"input={self.input!r} must be 'synthetic' or a stack file ending "
                                 f"{', '.join(sorted(SUFFIXES))} (TIFF, HDF5, Zarr); got suffix {suffix!r}")
            if self.dataset and stack_format(self.input) == "tiff":
                raise ValueError(f"dataset={self.dataset!r} names an array inside an HDF5 or Zarr file; "
                                 f"input={self.input!r} is a TIFF")
        if len(self.voxel_um) not in (0, 1, 3):
            raise ValueError(f"voxel_um={list(self.voxel_um)} must have 0 (from the file), 1 (isotropic) "
                             "or 3 (z, y, x) entries in um")
        if not self.max_in_memory_voxels >= 0:
            raise ValueError(f"max_in_memory_voxels={self.max_in_memory_voxels} must be >= 0 voxels")
        if self.block_jobs < 1:
            raise ValueError(f"block_jobs={self.block_jobs} must be >= 1 (1: the chain runs in sem_cells and "
                             "sem_branches alone)")
        if not self.plan_cores or min(self.plan_cores) < 1:
            raise ValueError(f"plan_cores={list(self.plan_cores)} must list core counts >= 1")
        if self.block_voxels < 16:
            raise ValueError(f"block_voxels={self.block_voxels} must be >= 16 voxels")
        sizes = self.accuracy_voxel_um
        if not sizes:
            raise ValueError("accuracy_voxel_um must list at least one voxel size (um)")
        if len(set(sizes)) != len(sizes):
            raise ValueError(f"accuracy_voxel_um={list(sizes)} lists a voxel size twice")
        if not any(math.isclose(v, self.synthetic_voxel_um) for v in sizes):
            raise ValueError(f"accuracy_voxel_um={list(sizes)} must include synthetic_voxel_um="
                             f"{self.synthetic_voxel_um} (the default, marked in the accuracy panel)")
        looks = self.accuracy_appearances
        unknown = [name for name in looks if name not in LOOK_NAMES]
        if unknown or len(set(looks)) != len(looks):
            raise ValueError(f"accuracy_appearances={list(looks)} must name distinct looks among "
                             f"{list(LOOK_NAMES)}")
        # the parameter objects validate their own ranges
        _ = (self.chain(), self.geometry, self.segment())
        for side in (self.side_um, self.calibration_side_um, self.accuracy_side_um):
            for v in (self.synthetic_voxel_um, *sizes):
                self.synthetic(side, v)

    @property
    def synthetic_input(self) -> bool:
        """Whether the analysed stack is the default synthetic one (else the user's file)."""
        return self.input == "synthetic"

    @property
    def synthetic_look(self) -> RenderParams:
        """The look of the synthetic stack and the quality stacks: ``synthetic_appearance`` on
        ``synthetic_resin`` with the SBF-SEM ``artefacts``."""
        return render_params(self.synthetic_appearance, self.synthetic_resin, artefacts=self.artefacts)

    def synthetic(self, side_um: float, voxel_um, render: RenderParams | None = None) -> SyntheticParams:
        """A synthetic block of side ``side_um`` (um) at voxel size ``voxel_um`` (um; one value
        for isotropic voxels or three, z y x), in the look ``render`` (default
        :attr:`synthetic_look`)."""
        voxel = tuple(float(v) for v in np.broadcast_to(np.asarray(voxel_um, dtype=np.float64).ravel(), (3,)))
        return SyntheticParams(side_um=side_um, voxel_um=voxel, packing=self.packing,
                               branch_cells=self.branch_cells, cells_per_cluster=self.cells_per_cluster,
                               render=self.synthetic_look if render is None else render)

    def segment(self, appearance: str | None = None, resin: str | None = None) -> SegmentParams:
        """The segmentation knobs, the look as configured for the input (``appearance``,
        ``resin``; "auto" detects it) unless given."""
        return SegmentParams(smooth_um=self.smooth_um, marker_depth_um=self.marker_depth_um,
                             min_cell_volume_um3=self.min_cell_volume_um3, max_foreground=self.max_foreground,
                             appearance=self.appearance if appearance is None else appearance,
                             resin=self.resin if resin is None else resin, neck_ratio=self.neck_ratio,
                             wall_um=self.wall_um, slice_gains=self.slice_gains)

    def chain(self, appearance: str | None = None, resin: str | None = None) -> ChainParams:
        """:meth:`segment` and the contact reach."""
        return ChainParams(self.segment(appearance, resin), self.reach_um)

    @property
    def geometry(self) -> BranchGeometryParams:
        return BranchGeometryParams(remesh_um=self.remesh_um, alpha_um=self.alpha_um,
                                    penetration_tol_um=self.penetration_tol_um,
                                    min_branch_cells=self.min_branch_cells)


# ---- input and synthetic stacks -------------------------------------------------------------------
def open_input(cfg: SemConfig, path: str | Path) -> Stack:
    """The stack to analyse: the synthetic Zarr of step ``synthetic_stack`` or the user's file."""
    if cfg.synthetic_input:
        return read_stack(path)
    return read_stack(path, cfg.voxel_um or None, cfg.dataset or None)


def in_memory(cfg: SemConfig, stack: Stack) -> bool:
    """Whether the chain runs on the whole stack at once (else blockwise: always when it is split
    into ``block_jobs`` > 1 group jobs)."""
    fits = float(np.prod(stack.shape, dtype=np.float64)) <= cfg.max_in_memory_voxels
    return fits and cfg.block_jobs == 1


def synthetic_stack(cfg: SemConfig, seed: int, image_path, labels_path) -> tuple[SyntheticStack, dict]:
    """The default synthetic stack, its image and ground-truth labels written as Zarr (rendered
    in slabs), and a summary (cells, bonds, broken bonds, branches, packing, look) for provenance."""
    params = cfg.synthetic(cfg.side_um, cfg.synthetic_voxel_um)
    stack = generate_zarr(params, seed, 0, SCENE_DEFAULT, image_path, labels_path)
    look = {"appearance": cfg.synthetic_appearance, "resin": cfg.synthetic_resin,
            "artefacts": {f.name: getattr(cfg.artefacts, f.name) for f in fields(ArtefactParams)}}
    return stack, {"cells": len(stack.cells), "bonds": len(stack.bonds),
                   "broken": int(stack.bonds.broken.sum()), "branches": int(stack.cells.branch.nunique()),
                   "packing": stack.packing, "look": look}


def calibration_stacks(cfg: SemConfig, seed: int, side_um: float, voxel_um, walls: str,
                       resin: str) -> list[SyntheticStack]:
    """The ``calibration_stacks`` clean synthetic stacks (no artefacts) of look ``walls`` on
    ``resin`` at voxel size ``voxel_um`` (um), side ``side_um`` (um)."""
    params = cfg.synthetic(side_um, voxel_um, render_params(walls, resin))
    return [generate(params, seed, i, SCENE_CALIBRATION)
            for i in track(range(cfg.calibration_stacks), desc="calibration stacks generated")]


def calibrate_model(cfg: SemConfig, seed: int, voxel_um, walls: str, resin: str,
                    chain: ChainParams | None = None) -> BondModel:
    """The bond model fitted on ``calibration_stacks`` clean synthetic stacks of the look ``walls``
    on ``resin`` at voxel size ``voxel_um`` (um), segmented by ``chain`` as the stacks it will
    score are (default: in that look, as sem_cells segmented a user stack; the appearance
    ``auto`` detects it on every calibration stack, as on a stack segmented with detection)."""
    log.info("calibrating the bond model on %s at voxel size %s um", look_name(walls, resin),
             np.round(np.asarray(voxel_um, dtype=np.float64), 6).tolist())
    stacks = calibration_stacks(cfg, seed, cfg.calibration_side_um, voxel_um, walls, resin)
    return calibrate(stacks, cfg.chain(walls, resin) if chain is None else chain)


def input_look(cfg: SemConfig, labels_path=None) -> tuple[tuple[str, str], str]:
    """The look the input's bond model is calibrated on, as (walls, resin), and where it comes
    from: the configured synthetic look for the synthetic input (its calibration stacks segmented
    as step ``cells`` segments the synthetic stack: ``appearance`` and ``resin`` as configured),
    else the appearance the segmentation of step ``cells`` used (read from ``labels_path``)."""
    if cfg.synthetic_input:
        return ((cfg.synthetic_appearance, cfg.synthetic_resin),
                f"the synthetic stack's configured look, segmented with appearance {cfg.appearance}")
    if labels_path is None:
        raise ValueError("a user stack's look comes from its label volume: pass labels_path")
    look = open_labels(labels_path)[1].appearance
    return (look.walls, look.resin), f"the appearance sem_cells used on the input ({look.source})"


def input_model(cfg: SemConfig, seed: int, stack: Stack, labels_path=None) -> tuple[BondModel, dict]:
    """The bond model of the input (:func:`calibrate_model` on :func:`input_look`) and what it was
    calibrated on, for provenance."""
    (walls, resin), source = input_look(cfg, labels_path)
    segment_as = cfg.chain() if cfg.synthetic_input else None
    model = calibrate_model(cfg, seed, stack.voxel_um, walls, resin, segment_as)
    return model, {"voxel_um": stack.voxel_um.tolist(), "appearance": {"walls": walls, "resin": resin,
                                                                        "from": source}}


def quality_model(cfg: SemConfig, seed: int) -> BondModel:
    """The bond model of the quality stacks: :func:`calibrate_model` on the synthetic look at the
    synthetic voxel size, appearance detected (as on the quality stacks)."""
    return calibrate_model(cfg, seed, cfg.synthetic_voxel_um, cfg.synthetic_appearance, cfg.synthetic_resin,
                           cfg.chain("auto", "auto"))


def save_model(model: BondModel, path, prov: dict) -> None:
    """Write the bond model atomically, with its provenance sidecar."""
    with io.atomic_path(path) as tmp:
        model.save(tmp)
    io.write_provenance(path, prov)


# ---- cells ----------------------------------------------------------------------------------------
def check_input(cfg: SemConfig, seed: int, stack: Stack) -> PreflightReport:
    """The preflight of the input (:func:`tangle.sem.preflight`), logged; raises
    :class:`~tangle.sem.PreflightError` (what it found, what the chain expects) for a stack the
    chain cannot handle."""
    report = preflight(stack.data, stack.voxel_um, cfg.segment(), cfg.cell_volume_um3, seed=seed)
    log.info("preflight of %s: %s voxels of %s um, dtype %s, intensities %g..%g (1st-99th percentile "
             "%g..%g, %d distinct in the centre)", stack.source, "x".join(map(str, report.shape)),
             list(report.voxel_um), report.dtype, report.intensity_min, report.intensity_max,
             report.intensity_p1, report.intensity_p99, report.distinct_values)
    log.info("preflight: foreground %.1f%% of the centre; appearance %s; cells about %.2g um "
             "(%.1f voxels) in half-width, for a configured cell volume of %g um^3 (%.2g um radius)",
             100 * report.foreground_share, report.appearance, report.cell_half_width_um,
             report.cell_half_width_voxels, cfg.cell_volume_um3, report.expected_half_width_um)
    for warning in report.warnings:
        log.warning("preflight: %s", warning)
    return report


@dataclass
class InputCells:
    """What step ``cells`` found: the per-cell table (None when cell groups were merged: the
    fanned-out chain's step ``branches`` writes it from the contact groups' moment sums), the
    label array, the segmentation record and the preflight report (as a dict; when cell groups
    were merged, the one step ``cells_plan`` made before it planned the blocks)."""

    cells: pd.DataFrame | None
    labels: zarr.Array
    record: SegmentationRecord
    preflight: dict


def segment_input(cfg: SemConfig, seed: int, stack: Stack, labels_path, plan_path=None,
                  group_paths=()) -> InputCells:
    """The preflight (:func:`check_input`: a stack the chain cannot handle stops here, before any
    output), then the segmentation of the input into a Zarr label volume at ``labels_path``
    (int32, attributes ``voxel_um`` and ``segmentation``, the :class:`~tangle.sem.SegmentationRecord`):
    in this job, or, with ``block_jobs`` > 1, merged from the cell groups ``group_paths`` of
    step ``cells_group`` on the block plan ``plan_path`` of step ``cells_plan`` (whose preflight
    of the same stack is not repeated)."""
    report = (io.read_provenance(plan_path) or {}).get("preflight") if group_paths else None
    if report is None:
        report = check_input(cfg, seed, stack).as_dict()
    memory = in_memory(cfg, stack)
    log.info("cells of %s (%s voxels, %s)", stack.source, "x".join(map(str, stack.shape)),
             "in memory" if memory else f"blockwise, blocks of {cfg.block_voxels}^3 voxels"
             + (f" segmented by {cfg.block_jobs} group jobs" if group_paths else ""))
    labels = create_zarr(labels_path, stack.shape, np.int32, stack.voxel_um)
    if group_paths:
        plan = load_plan(plan_path)
        cells, record = None, labels_from_groups(labels, plan, group_paths, cfg.segment(), stack.source)
    else:
        cells, record = find_cells(stack, labels, cfg.segment(), seed, in_memory=memory,
                                   core_voxels=cfg.block_voxels)
    labels.attrs["segmentation"] = record.to_attrs()
    log.info("%d cells; appearance %s; labelled at a smoothing of %g um", record.n_cells,
             record.appearance.describe(), record.smooth_um)
    return InputCells(cells, labels, record, report)


def plan_input_blocks(cfg: SemConfig, seed: int, stack: Stack, plan_path) -> dict:
    """Step ``cells_plan``: the preflight (:func:`check_input`), then the block plan of the input
    (:func:`~tangle.sem.plan_blocks`: gains, appearance, thresholds, block grid) written to
    ``plan_path``; returns a summary for provenance."""
    report = check_input(cfg, seed, stack)
    plan = plan_blocks(stack, cfg.segment(), core_voxels=cfg.block_voxels, seed=seed)
    save_plan(plan, plan_path)
    log.info("block plan: %d blocks of %d^3 voxels (halo %s voxels); appearance %s", len(plan.cores),
             plan.core_voxels, list(plan.halo), plan.appearance.describe())
    return {"blocks": len(plan.cores), "preflight": report.as_dict(), "appearance": plan.appearance.as_dict()}


def segment_input_group(cfg: SemConfig, stack: Stack, plan_path, group: int, path) -> int:
    """Step ``cells_group``: the cells of the blocks of group ``group`` of ``block_jobs``
    (:func:`~tangle.sem.write_cell_group`) into the Zarr group ``path``; returns their number."""
    plan = load_plan(plan_path)
    found = write_cell_group(stack, plan, cfg.segment(), group, cfg.block_jobs, path)
    blocks = cell_group_blocks(plan, group, cfg.block_jobs)
    span = f"blocks {blocks[0]} to {blocks[-1]}" if len(blocks) else "no blocks"
    log.info("group %d of %d: %d cells in %s", group, cfg.block_jobs, found, span)
    return found


def open_labels(path: str | Path) -> tuple[zarr.Array, SegmentationRecord]:
    """The label volume of step ``cells`` and its segmentation record."""
    labels = zarr.open_array(str(path), mode="r")
    if "segmentation" not in labels.attrs:
        raise ValueError(f"label volume {path} has no segmentation record: rerun sem_cells")
    return labels, SegmentationRecord.from_attrs(labels.attrs["segmentation"])


def export_labels(labels: zarr.Array, path, stack: Stack) -> None:
    """The cell labels as an ImageJ TIFF (uint16, or float32 beyond 65535 cells)."""
    n = SegmentationRecord.from_attrs(labels.attrs["segmentation"]).n_cells
    with io.atomic_path(path) as tmp:
        write_label_tiff(tmp, labels, stack.voxel_um, n)


def slices_figure(stack: Stack, labels: zarr.Array, appearance: str = ""):
    """Orthogonal slices through the stack's centre (z, y, x planes) with the cell label outlines
    drawn over the grey levels, axes in um, to check the segmentation by eye; ``appearance`` (the
    look the cells were segmented in) goes into the title."""
    import matplotlib.pyplot as plt
    from skimage.segmentation import find_boundaries

    centre = [s // 2 for s in stack.shape]
    voxel = stack.voxel_um
    planes = [(f"z = {centre[0] * voxel[0]:.1f} um", (centre[0], slice(None), slice(None)), (1, 2), "x", "y"),
              (f"y = {centre[1] * voxel[1]:.1f} um", (slice(None), centre[1], slice(None)), (0, 2), "x", "z"),
              (f"x = {centre[2] * voxel[2]:.1f} um", (slice(None), slice(None), centre[2]), (0, 1), "y", "z")]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.8), layout="constrained")
    for ax, (title, index, dims, xlabel, ylabel) in zip(axes, planes, strict=True):
        grey = np.asarray(stack.data[index], dtype=np.float64)
        lab = np.asarray(labels[index])
        lo, hi = np.percentile(grey, [1, 99])
        extent = (0, grey.shape[1] * voxel[dims[1]], grey.shape[0] * voxel[dims[0]], 0)
        ax.imshow(grey, cmap="gray", vmin=lo, vmax=hi if hi > lo else lo + 1, extent=extent,
                  interpolation="nearest")
        edges = np.ma.masked_where(~find_boundaries(lab, mode="inner"), np.ones(lab.shape))
        ax.imshow(edges, cmap="autumn", alpha=0.7, extent=extent, interpolation="nearest")
        ax.set(title=f"{title}: {len(np.unique(lab[lab > 0]))} cells", xlabel=f"{xlabel} (um)",
               ylabel=f"{ylabel} (um)")
    look = f"; segmented as {appearance}" if appearance else ""
    fig.suptitle(f"{Path(stack.source).name}: cell label outlines (red) on the grey levels{look}")
    return fig


# ---- branches -------------------------------------------------------------------------------------
@dataclass
class BranchTables:
    """The tables of step ``branches`` (``cells``: the per-cell shapes of the chain, written here
    when cell groups were merged, see :class:`InputCells`)."""

    cells: pd.DataFrame
    cell_branches: pd.DataFrame
    bonds: pd.DataFrame
    branches: pd.DataFrame
    penetrations: pd.DataFrame
    coordination: pd.DataFrame
    note: str
    appearance: dict


def branch_tables(cfg: SemConfig, stack: Stack, labels_path, model: BondModel | None, mesh_dir,
                  chain_path=None, geometry_paths=()) -> BranchTables:
    """Contacts, bonds, branches, meshes (written to ``mesh_dir``), hull penetrations and
    coordination numbers of the cells of step ``cells``: in this job, or, with ``block_jobs`` > 1,
    from the chain of step ``bonds`` (``chain_path``) and the branch geometries of the groups of
    step ``geometry_group`` (``geometry_paths``; ``model`` is then not used)."""
    labels, record = open_labels(labels_path)
    if chain_path is None:
        found = analyse_labels(labels, stack, record, model, cfg.reach_um, cfg.geometry,
                               in_memory=in_memory(cfg, stack), core_voxels=cfg.block_voxels)
    else:
        chain, _ = load_chain(chain_path, labels)
        geoms = read_geometry_groups(geometry_paths, chain, cfg.geometry)
        found = with_coordination(chain, geoms, cfg.geometry)
    write_meshes(found.geoms, mesh_dir)
    res = found.chain
    note = ""
    if found.coordinated:
        coordination = found.table[["branch", "cells", "z"]]
    else:
        note = (f"coordination numbers need at least {MIN_COORDINATED_BRANCHES} branches of "
                f">= {cfg.min_branch_cells} cells (sem.min_branch_cells); this stack has {len(found.geoms)}")
        log.warning("sem_branches: %s: the coordination table is empty", note)
        empty = pd.Series([], dtype=np.int64)
        coordination = pd.DataFrame({"branch": empty, "cells": empty, "z": empty})
    log.info("%d cells (%s), %d bonds, %d branches of >= %d cells", len(res.shapes),
             record.appearance.describe(), len(res.bonds), len(found.geoms), cfg.min_branch_cells)
    return BranchTables(
        cells=res.shapes,
        cell_branches=pd.DataFrame({"label": res.shapes["label"], "branch": res.branch}),
        bonds=res.bonds, branches=found.table, penetrations=penetration_table(found),
        coordination=coordination, note=note, appearance=record.appearance.as_dict())


def contacts_input_group(cfg: SemConfig, stack: Stack, labels_path, group: int, path) -> None:
    """Step ``contacts_group``: the moment and contact face sums of the blocks of group ``group``
    of ``block_jobs`` (:func:`~tangle.sem.write_contact_group`), written to ``path``."""
    labels, record = open_labels(labels_path)
    write_contact_group(labels, stack.data, record, stack.voxel_um, cfg.reach_um, cfg.block_voxels, group,
                        cfg.block_jobs, path)


def bonds_input(cfg: SemConfig, stack: Stack, labels_path, model: BondModel, group_paths,
                chain_path) -> dict:
    """Step ``bonds``: cell shapes and contacts merged from the contact groups, bud-scar rings,
    bonds and branches (:func:`~tangle.sem.chain_from_groups`), written to ``chain_path``;
    returns a summary for provenance."""
    labels, record = open_labels(labels_path)
    chain, box = chain_from_groups(group_paths, labels, stack.data, record, stack.voxel_um, model,
                                   cfg.block_voxels)
    save_chain(chain, box, chain_path)
    log.info("%d cells, %d contacts, %d bonds", len(chain.shapes), len(chain.pairs), len(chain.bonds))
    return {"cells": len(chain.shapes), "contacts": len(chain.pairs), "bonds": len(chain.bonds)}


def geometry_input_group(cfg: SemConfig, labels_path, chain_path, group: int, path) -> int:
    """Step ``geometry_group``: the surfaces, hulls and alpha shapes of group ``group``'s share of
    the kept branches (:func:`~tangle.sem.write_geometry_group`), pickled to ``path``."""
    labels, _ = open_labels(labels_path)
    chain, box = load_chain(chain_path, labels)
    voxel = labels.attrs["voxel_um"]
    n = write_geometry_group(labels, chain, box, voxel, cfg.geometry, group, cfg.block_jobs, path)
    log.info("group %d of %d: %d branch geometries", group, cfg.block_jobs, n)
    return n


# ---- planning the blockwise chain ---------------------------------------------------------------
PLAN_SHAPES_VOXELS = (2048, 4000)


def input_shape(cfg: SemConfig, stack_path=None) -> tuple[tuple[int, int, int], float]:
    """The shape (voxels) and the smallest voxel size (um) of the input: from the config for the
    synthetic stack (which need not exist yet), else from the header of the user's file."""
    if cfg.synthetic_input:
        n = int(round(cfg.side_um / cfg.synthetic_voxel_um))
        return (n, n, n), float(cfg.synthetic_voxel_um)
    stack = open_input(cfg, stack_path)
    return tuple(int(s) for s in stack.shape), float(np.min(stack.voxel_um))


def plan_report(cfg: SemConfig, shape, voxel_um: float) -> str:
    """Markdown: the jobs, memory and time of every stage of the blockwise chain on the input with
    ``block_jobs`` jobs, and the projected wall time of the input and of cubes of
    :data:`PLAN_SHAPES_VOXELS` voxels on ``plan_cores`` cores (:mod:`tangle.sem.job_plan`)."""
    stages = plan_stages(shape, voxel_um, cfg.block_voxels, cfg.block_jobs)
    lines = [f"# Plan of the blockwise SEM chain: {'x'.join(map(str, shape))} voxels of {voxel_um:g} um, "
             f"blocks of {cfg.block_voxels}^3, {cfg.block_jobs} jobs per stage", "",
             f"Per-voxel and per-cell costs measured with one core per group job ({MEASURED.source}), "
             f"a start-up of {MEASURED.job_start_s:.0f} s per job; the merges' memory a line in the "
             "stack's voxels through two measured sizes, the last merge's plus its dense penetration "
             "matrix (a byte per pair of branches); a job's resources in the workflow are twice these "
             "plus 1 GB and 10 minutes.", "",
             "| stage | jobs | seconds per job | peak MB per job |", "| --- | --- | --- | --- |"]
    lines += [f"| {s.stage} | {s.jobs} | {s.seconds_per_job:.0f} | {s.mem_mb:.0f} |" for s in stages]
    walls = [(c, projected_wall_seconds(plan_stages(shape, voxel_um, cfg.block_voxels, c), c))
             for c in sorted({1, *cfg.plan_cores})]
    lines += ["", "Projected wall time of the input, one job per core and stage: "
              + "; ".join(f"{c} core{'s' * (c > 1)} {w / 3600:.2f} h" for c, w in walls) + "."]
    cubes = {f"{n}^3 at {voxel_um:g} um": (n, n, n) for n in PLAN_SHAPES_VOXELS}
    table = projection_table(cubes, voxel_um, cfg.block_voxels, list(cfg.plan_cores))
    lines += ["", "## Cubes of 2048^3 and 4000^3 voxels at the input's voxel size", "",
              "| stack | cores | wall (h) | one core (h) | peak MB per job |",
              "| --- | --- | --- | --- | --- |"]
    lines += [f"| {r.stack} | {r.cores} | {r.wall_hours:.2f} | {r.serial_hours:.1f} | "
              f"{r.peak_mb_per_job:.0f} |" for r in table.itertuples()]
    return "\n".join(lines) + "\n"


def group_job_resource(stage: str, resource: str, n_groups: int):
    """A rule's ``mem_mb`` or ``runtime`` (minutes) for a job of ``stage`` (the start of a
    :class:`~tangle.sem.job_plan.StagePlan` name) of ``n_groups`` group jobs: a function of the
    job's input ``plan`` (the block plan), so Snakemake evaluates it when the plan exists; twice
    the projected cost plus 1 GB or 10 minutes. A ``stage`` that names no stage, or more than one,
    is a ValueError here, when the rule is defined."""
    if resource not in ("mem_mb", "runtime"):
        raise ValueError(f"resource={resource!r} must be 'mem_mb' or 'runtime'")
    names = [s.stage for s in plan_stages((512, 512, 512), 0.25, 192, max(n_groups, 1))]
    index = [k for k, name in enumerate(names) if name.startswith(stage)]
    if len(index) != 1:
        raise ValueError(f"stage={stage!r} must start exactly one of the job plan's stages {names}")

    def estimate(wildcards, input):
        plan = load_plan(input.plan)
        row = plan_stages(plan.shape, min(plan.voxel_um), plan.core_voxels, n_groups)[index[0]]
        if resource == "mem_mb":
            return int(2 * row.mem_mb + 1000)
        return int(2 * row.seconds_per_job / 60 + 10)

    return estimate


# ---- quality, accuracy, paper rows ----------------------------------------------------------------
def quality_table(cfg: SemConfig, seed: int, replicate: int, model: BondModel) -> pd.DataFrame:
    """Quality of the chain (appearance detected) against the ground truth of quality stack
    ``replicate``, in the synthetic look (one row; column ``appearance`` says what was detected)."""
    stack = generate(cfg.synthetic(cfg.calibration_side_um, cfg.synthetic_voxel_um), seed, replicate,
                     SCENE_QUALITY)
    row = evaluate(stack, model, cfg.chain("auto", "auto"), cfg.geometry)
    return pd.DataFrame([{"replicate": replicate, "packing": stack.packing, **row}])


def collect_quality(cfg: SemConfig, tables: list[pd.DataFrame]) -> pd.DataFrame:
    """The quality rows of the ``quality_stacks`` quality stacks in one table (refusing a
    missing or repeated replicate)."""
    table = pd.concat(tables, ignore_index=True)
    if sorted(table["replicate"]) != list(range(cfg.quality_stacks)):
        raise ValueError(f"quality tables hold replicates {sorted(table['replicate'])}, expected "
                         f"0..{cfg.quality_stacks - 1} (sem.quality_stacks = {cfg.quality_stacks})")
    return table


@dataclass(frozen=True)
class LookCondition:
    """One condition of the look rows of the accuracy table: the knob (curve) it stands for, its
    value, the appearance (walls, resin) and render parameters of its stack, and whether it is the
    configured synthetic look."""

    knob: str
    value: float
    walls: str
    resin: str
    render: RenderParams
    is_default: bool


def look_conditions(cfg: SemConfig) -> list[LookCondition]:
    """The looks of the accuracy study: every appearance of ``accuracy_appearances`` (clean), then
    every artefact switched on in ``accuracy_artefacts``, one at a time on the synthetic
    appearance, and all of them together when there are several."""
    synthetic = (cfg.synthetic_appearance, cfg.synthetic_resin)
    out = [LookCondition(f"appearance: {name} (voxel um)", float(cfg.synthetic_voxel_um), *LOOK_NAMES[name],
                         render_params(*LOOK_NAMES[name]),
                         LOOK_NAMES[name] == synthetic and not cfg.artefacts.active)
           for name in cfg.accuracy_appearances]
    strengths = {f.name: getattr(cfg.accuracy_artefacts, f.name) for f in fields(ArtefactParams)
                 if f.name not in ARTEFACT_SWITCHES}
    switched = {k: getattr(cfg.accuracy_artefacts, k) for k in ARTEFACT_SWITCHES
                if getattr(cfg.accuracy_artefacts, k)}
    for name, value in switched.items():
        art = ArtefactParams(**strengths, **{name: value})
        out.append(LookCondition(ARTEFACT_SWITCHES[name], float(value), *synthetic,
                                 render_params(*synthetic, artefacts=art), False))
    if len(switched) > 1:
        out.append(LookCondition("artefacts: all of the above (count)", float(len(switched)), *synthetic,
                                 render_params(*synthetic, artefacts=cfg.accuracy_artefacts), False))
    return out


class _Study:
    """The accuracy study's bond models (calibrated on clean stacks of a look at a voxel size, the
    appearance detected on each as on the scored stacks) and scores (the chain, appearance
    detected, on the accuracy stack of a :class:`SyntheticParams`), each computed once: the
    default look's stack is both a voxel-size and a look condition."""

    def __init__(self, cfg: SemConfig, seed: int):
        self.cfg, self.seed, self.models, self.scores = cfg, seed, {}, {}

    def model(self, walls: str, resin: str, voxel_um: float) -> BondModel:
        key = (walls, resin, float(voxel_um))
        if key not in self.models:
            cfg = self.cfg
            stacks = calibration_stacks(cfg, self.seed, cfg.accuracy_side_um, voxel_um, walls, resin)
            self.models[key] = calibrate(stacks, cfg.chain("auto", "auto"))  # detected, as scored
        return self.models[key]

    def score(self, params: SyntheticParams, walls: str, resin: str) -> tuple[dict | None, float, str]:
        """(quality row or None, wall time of chain + geometry (s), why it failed) on the stack of
        ``params`` with the model of look ``walls`` on ``resin`` at its voxel size (a failure to
        calibrate is a failure of the setting too)."""
        if params not in self.scores:
            t0 = time.perf_counter()
            try:
                model = self.model(walls, resin, params.voxel_um[0])
                stack = generate(params, self.seed, 0, SCENE_ACCURACY)
                t0 = time.perf_counter()
                row = evaluate(stack, model, self.cfg.chain("auto", "auto"), self.cfg.geometry)
                self.scores[params] = (row, time.perf_counter() - t0, "")
            except ValueError as err:  # the chain cannot work on this stack: say why
                self.scores[params] = (None, time.perf_counter() - t0, str(err))
        return self.scores[params]


def accuracy_rows(cfg: SemConfig, seed: int) -> list[dict]:
    """The SEM rows for :func:`tangle.accuracy.accuracy_table`: the ``segmentation`` panel
    (partition error, 1 - ARI, and wall time per stack against voxel size, the bond model
    calibrated at every voxel size) and the look panels (:func:`look_rows`)."""
    study = _Study(cfg, seed)
    rows = []
    for v in track(cfg.accuracy_voxel_um, desc="accuracy voxel sizes"):
        params = cfg.synthetic(cfg.accuracy_side_um, v)
        row, cost, why = study.score(params, cfg.synthetic_appearance, cfg.synthetic_resin)
        if row is None:
            error, note = float("nan"), f"failed at {v:g} um: {why}"
        else:
            error = max(1.0 - row["ari"], 0.0)
            note = (f"synthetic {cfg.accuracy_side_um:g} um block; branches exact "
                    f"{row['branches_exact_share']:.2f}, bond precision {row['bond_precision']:.2f}, "
                    f"recall {row['bond_recall']:.2f}, AP50 {row['ap50']:.2f}")
        rows.append({"panel": "segmentation", "knob": "voxel size (um)", "knob_value": float(v),
                     "error": error, "error_label": "1 - adjusted Rand index of the branch partition",
                     "cost": cost, "cost_label": "wall time per stack, chain + geometry (s)",
                     "is_default": bool(np.isclose(v, cfg.synthetic_voxel_um)), "note": note})
    return rows + look_rows(cfg, study)


def look_rows(cfg: SemConfig, study: _Study) -> list[dict]:
    """Cell AP@0.5, bond precision and recall and branch ARI (each as 1 - score, one panel each)
    of the chain, appearance detected, on a stack of every look of :func:`look_conditions` at
    ``synthetic_voxel_um``; the bond model calibrated on clean stacks of the look's appearance (as
    for a user stack: the artefacts are what the chain must withstand)."""
    rows = []
    for cond in track(look_conditions(cfg), desc="accuracy looks"):
        params = cfg.synthetic(cfg.accuracy_side_um, cfg.synthetic_voxel_um, cond.render)
        row, cost, why = study.score(params, cond.walls, cond.resin)
        for metric, panel, label in LOOK_METRICS:
            if row is None:
                error, note = float("nan"), f"failed: {why}"
            else:
                error = max(1.0 - float(row[metric]), 0.0) if math.isfinite(row[metric]) else float("nan")
                note = (f"synthetic {cfg.accuracy_side_um:g} um block; detected {row['appearance']}; "
                        f"AP50 {row['ap50']:.3f}, bond precision {row['bond_precision']:.3f}, recall "
                        f"{row['bond_recall']:.3f}, ARI {row['ari']:.3f}, adapted Rand error "
                        f"{row['adapted_rand_error']:.3f}")
            rows.append({"panel": panel, "knob": cond.knob, "knob_value": cond.value, "error": error,
                         "error_label": label, "cost": cost,
                         "cost_label": "wall time per stack, chain + geometry (s)",
                         "is_default": cond.is_default, "note": note})
    return rows


def paper_rows(cfg: SemConfig, branches: pd.DataFrame) -> list[Reproduced]:
    """Figure 2f rows judged by :func:`tangle.paper.judge` from the branch table of step
    ``branches`` (one row per branch of >= ``min_branch_cells`` cells, column ``z``): branch count,
    mean z (uncertainty: its standard error, sd / sqrt(n)), and the shares with z >= 2 and z >= 1.
    With fewer than two branches only the count is judged; the others say why they are not
    reproduced."""
    source = input_kind(cfg.synthetic_input)
    where = "synthetic stack: its branches are generated" if cfg.synthetic_input else "user stack"
    n = len(branches)
    count = judge("fig2f_n_branches", n, note=f"{where}; branches with at least sem.min_branch_cells cells",
                  input=source)
    if n < MIN_COORDINATED_BRANCHES:
        why = (f"coordination numbers need at least {MIN_COORDINATED_BRANCHES} branches of "
               f">= {cfg.min_branch_cells} cells (sem.min_branch_cells); the stack has {n}")
        log.warning("sem_paper_rows: %s", why)
        rest = ("fig2f_mean_z", "fig2f_share_z2", "fig2f_all_z1")
        return [count] + [not_reproduced(key, why, source) for key in rest]
    s = coordination_summary(branches["z"].to_numpy())
    se = s["sd_z"] / math.sqrt(s["branches"])
    return [
        count,
        judge("fig2f_mean_z", s["mean_z"], se,
              note=f"{where}; uncertainty = standard error; sd {s['sd_z']:.2f}", input=source),
        judge("fig2f_share_z2", s["share_z2"], note=where, input=source),
        judge("fig2f_all_z1", s["share_z1"], note=where, input=source),
    ]
