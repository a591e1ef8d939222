"""The SEM workflow steps, one function per rule, so the workflow scripts stay thin adapters."""

from __future__ import annotations

import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from tangle.paper import REPORTED_BY_KEY, Reproduced, verdict_numbers
from tangle.sem.analysis import (
    analyse,
    coordination_summary,
    entangled_selection,
    evaluate,
)
from tangle.sem.blockwise_chain import analyse_blockwise
from tangle.sem.bonds import BondModel
from tangle.sem.branches import write_meshes
from tangle.sem.chain import calibrate
from tangle.sem.settings import (
    SCENE_ACCURACY,
    SCENE_CALIBRATION,
    SCENE_DEFAULT,
    SCENE_QUALITY,
    SemSettings,
)
from tangle.sem.stack_io import Stack, read_stack
from tangle.sem.synthetic import SyntheticParams, generate, generate_zarr


def open_input(settings: SemSettings, path: str | Path) -> Stack:
    """The stack to analyse: the synthetic Zarr written by :func:`write_synthetic` or the user's."""
    if settings.synthetic_input:
        return read_stack(path)
    return read_stack(path, settings.voxel_um or None, settings.dataset or None)


def write_synthetic(settings: SemSettings, seed: int, image_path, labels_path, cells_csv, bonds_csv) -> dict:
    """Generate the default synthetic stack; write image and ground-truth labels (Zarr, rendered
    in slabs) and the ground-truth cell and bond tables. Returns a summary for provenance."""
    stack = generate_zarr(settings.synthetic(), seed, 0, SCENE_DEFAULT, image_path, labels_path)
    stack.cells.to_csv(cells_csv, index=False)
    stack.bonds.to_csv(bonds_csv, index=False)
    return {
        "cells": len(stack.cells),
        "bonds": len(stack.bonds),
        "broken": int(stack.bonds.broken.sum()),
        "branches": int(stack.cells.branch.nunique()),
        "packing": stack.packing,
    }


def _calibration_params(settings: SemSettings, voxel_um) -> SyntheticParams:
    return dataclasses.replace(
        settings.synthetic(settings.calibration_side_um), voxel_um=tuple(float(v) for v in voxel_um)
    )


def calibrate_model(settings: SemSettings, seed: int, voxel_um) -> BondModel:
    """Fit the bond model on ``calibration_stacks`` synthetic stacks at the input's voxel size."""
    params = _calibration_params(settings, voxel_um)
    stacks = [generate(params, seed, i, SCENE_CALIBRATION) for i in range(settings.calibration_stacks)]
    return calibrate(stacks, settings.chain())


def branches_step(settings: SemSettings, seed: int, stack: Stack, model: BondModel, mesh_dir):
    """Branches, meshes and coordination numbers of the input stack.

    Stacks of more than ``max_in_memory_voxels`` voxels run blockwise, with the cell labels in a
    temporary Zarr beside ``mesh_dir``. Returns (cells, bonds, branches, coordination, selection)
    tables; meshes go to ``mesh_dir``.
    """
    if np.prod(stack.shape, dtype=np.float64) > settings.max_in_memory_voxels:
        parent = Path(mesh_dir).parent
        parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=parent, prefix=".sem-labels-") as tmp:
            found = analyse_blockwise(stack, model, settings.chain(), settings.geometry(), tmp, seed)
    else:
        found = analyse(stack.read(), stack.voxel_um, model, settings.chain(), settings.geometry(), seed)
    write_meshes(found.geoms, mesh_dir)
    res = found.chain
    cells = res.shapes.assign(branch=res.branch)
    coordination = found.table[["branch", "cells", "z"]]
    selection = entangled_selection(found.geoms, settings.penetration_tol_um, settings.figure_branch_cells)
    selection["mesh"] = [f"branch_{b:04d}.ply" for b in selection.branch]
    return cells, res.bonds, found.table, coordination, selection


def quality_step(settings: SemSettings, seed: int, replicate: int, model: BondModel) -> pd.DataFrame:
    """Quality of the chain on quality stack ``replicate`` (one row)."""
    params = _calibration_params(settings, (settings.synthetic_voxel_um,) * 3)
    stack = generate(params, seed, replicate, SCENE_QUALITY)
    row = evaluate(stack, model, settings.chain(), settings.geometry())
    return pd.DataFrame([{"replicate": replicate, "packing": stack.packing, **row}])


def accuracy_rows(settings: SemSettings, seed: int) -> list[dict]:
    """Segmentation accuracy panel: partition error (1 - ARI; exact share in the note) and wall
    time per stack against voxel size; the bond model is calibrated at every voxel size."""
    rows = []
    for v in settings.accuracy_voxel_um:
        params = settings.synthetic(settings.accuracy_side_um, v)
        default = bool(np.isclose(v, settings.synthetic_voxel_um))
        t0 = time.perf_counter()
        try:
            model = calibrate(
                [generate(params, seed, i, SCENE_CALIBRATION) for i in range(settings.calibration_stacks)],
                settings.chain(),
            )
            stack = generate(params, seed, 0, SCENE_ACCURACY)
            t0 = time.perf_counter()
            row = evaluate(stack, model, settings.chain(), settings.geometry())
        except ValueError as err:  # the chain cannot work at this voxel size: say why
            error = float("nan")
            note = f"failed at {v:g} um: {err}"
        else:
            error = max(1.0 - row["ari"], 0.0)
            note = (
                f"synthetic {settings.accuracy_side_um:g} um block; branches exact "
                f"{row['branches_exact_share']:.2f}, bond precision "
                f"{row['bond_precision']:.2f}, recall {row['bond_recall']:.2f}, "
                f"AP50 {row['ap50']:.2f}"
            )
        rows.append(
            {
                "panel": "segmentation",
                "knob": "voxel size (um)",
                "knob_value": float(v),
                "error": error,
                "error_label": "1 - adjusted Rand index of the branch partition",
                "cost": time.perf_counter() - t0,
                "cost_label": "wall time per stack, chain + geometry (s)",
                "is_default": default,
                "note": note,
            }
        )
    return rows


def paper_rows(coordination: pd.DataFrame, synthetic: bool) -> list[Reproduced]:
    """Rows for Figure 2f: branch count, mean z, shares with z >= 1 and z >= 2.

    The mean's uncertainty is its standard error; the verdict compares the two means by their
    standard errors (the paper's +- is the sd over its 38 branches, so its standard error is
    sd / sqrt(38)).
    """
    s = coordination_summary(coordination.z.to_numpy())
    source = "synthetic" if synthetic else "user data"
    note = "synthetic stack: its branches are generated" if synthetic else "user stack"
    se = float(s["sd_z"] / np.sqrt(s["branches"])) if s["branches"] > 1 else None
    paper_n = float(REPORTED_BY_KEY["fig2f_n_branches"].value)
    rows = []
    for key, value, unc, extra in (
        ("fig2f_n_branches", s["branches"], None, "branches with at least sem.min_branch_cells cells"),
        ("fig2f_mean_z", s["mean_z"], se, f"uncertainty = standard error; sd {s['sd_z']:.2f}"),
        ("fig2f_share_z2", s["share_z2"], None, ""),
        ("fig2f_all_z1", s["share_z1"], None, ""),
    ):
        rep = REPORTED_BY_KEY[key]
        paper_unc = rep.uncertainty / paper_n**0.5 if key == "fig2f_mean_z" else rep.uncertainty
        verdict = verdict_numbers(float(rep.value), paper_unc, float(value), unc, rel_tol=0.05)
        rows.append(
            Reproduced(key, float(value), unc, verdict, source, "; ".join(filter(None, (note, extra))))
        )
    return rows
