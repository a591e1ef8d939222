"""What the blockwise SEM chain costs before it runs: jobs, memory and run time per job, and the
projected wall time of a stack on a number of cores, from per-block costs measured by
``benchmarks/bench_sem_jobs.py`` (one core per group job). The workflow's group-job resources (memory and
Slurm run time) and the ``sem_plan`` target use it.

The model: the block plan costs a fixed time (four sample blocks and the central block settle the
thresholds and the look, whatever the stack's size); a stage's block jobs cost their blocks'
voxels (a block with its halo for the cells, the core for shapes and contacts; every block counted
whole) times the measured cost per voxel, its merge the stack's voxels times the merge cost per
voxel; branch geometry costs the cells (the stack's volume times the cell density) times the
measured cost per cell; the last merge (tables, meshes, coordination) the stack's voxels times its
cost per voxel (its work grows with the branches, so with the volume). Every job also pays a
fixed start-up (the process, imports, numba's cache, opening the plan and the volumes). Jobs of a
stage run ``cores`` at a time, the stages and merges one after another; file-system contention
between many jobs is not modelled, and the slowdown of jobs sharing a machine only as far as the
measured costs carry it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tangle.sem.blocks import block_count


@dataclass(frozen=True)
class MergeMemory:
    """Peak memory of a merge job, a straight line in the stack's voxels (at the measurement's
    voxel size, so also in its cells): ``base_mb`` (the process, imports, block buffers) plus
    ``bytes_per_voxel``, fitted through two measured stack sizes."""

    base_mb: float
    bytes_per_voxel: float

    def mb(self, voxels: float) -> float:
        """The peak (MB) for a stack of ``voxels`` voxels."""
        return self.base_mb + self.bytes_per_voxel * voxels / 1e6


@dataclass(frozen=True)
class StageCosts:
    """Measured costs of one core per group job: seconds of the block plan (``plan_s``: preflight,
    drift gains, look and thresholds; taken as fixed, since its sample blocks are; only the drift gains read
    every slice, 2.1 s of an 18.7 s plan at 512^3, measured, so about 2.5 min at 4000^3 are left
    out), nanoseconds per voxel (of a
    block with its halo for ``cells``, of a block core for ``contacts``, of the stack for the
    merges: ``cells_merge``, ``bonds`` and ``tables``), milliseconds per cell for the
    branch ``geometry``, peak bytes per voxel of a block with its halo, the peak of a geometry job,
    the three merges' peaks (:class:`MergeMemory`), the cell and kept-branch densities
    (per um^3) of the measurement stack, the start-up every job pays (``job_start_s``, seconds;
    not in the per-voxel costs), and where the numbers come from."""

    plan_s: float
    cells_ns: float
    contacts_ns: float
    cells_merge_ns: float
    bonds_ns: float
    tables_ns: float
    geometry_ms_per_cell: float
    block_bytes_per_voxel: float
    geometry_peak_mb: float
    cells_merge_mem: MergeMemory
    bonds_mem: MergeMemory
    tables_mem: MergeMemory
    cells_per_um3: float
    branches_per_um3: float
    job_start_s: float
    source: str


# benchmarks/results/sem_jobs.md: `bench_sem_jobs.py --side-voxels 1024 --runs 1:1,4:2` on an idle
# two-core machine (a synthetic 1024^3 stack of 0.25 um voxels, 61675 cells, 2336 kept branches,
# blocks of 192^3), from the Snakemake benchmark files of its four-job run on two cores: two group
# jobs at a time (each about 7% slower than alone), the merges on two threads; less the start-up per
# job, which comes from the eight- against the one-job run on one core at 512^3 (602.3 against 467.0
# job seconds, 26 jobs more). The bonds, branch geometry and last merge (their seconds, the
# geometry peak) from the same run's sem_bonds, sem_geometry_group and sem_branches rerun with the
# geometry pickles without trimesh's intermediates (3205c27; sem_jobs.md, "Since the timed run");
# the merges' memory lines through those peaks and a four-job 512^3 run's (the cells merge's peak
# does not grow: 781 MB at 512^3, 767 MB at 1024^3).
MEASURED = StageCosts(
    plan_s=30.2,
    cells_ns=445.2,
    contacts_ns=324.1,
    cells_merge_ns=41.3,
    bonds_ns=28.5,
    tables_ns=17.2,
    geometry_ms_per_cell=14.81,
    block_bytes_per_voxel=59.5,
    geometry_peak_mb=1666.8,
    cells_merge_mem=MergeMemory(781.1, 0.0),
    bonds_mem=MergeMemory(518.0, 0.2723),
    tables_mem=MergeMemory(311.6, 0.9197),
    cells_per_um3=61675 / 256.0**3,
    branches_per_um3=2336 / 256.0**3,
    job_start_s=5.2,
    source="benchmarks/results/sem_jobs.md",
)


@dataclass(frozen=True)
class StagePlan:
    """One stage of the chain: its jobs, the largest job's seconds and peak memory (MB)."""

    stage: str
    jobs: int
    seconds_per_job: float
    mem_mb: float


def plan_stages(shape, voxel_um: float, core_voxels: int, block_jobs: int, halo_um: float = 14.0,
                costs: StageCosts = MEASURED) -> list[StagePlan]:
    """The stages of the blockwise chain of a stack of ``shape`` voxels of ``voxel_um`` (um) in
    blocks of ``core_voxels`` and ``block_jobs`` jobs per fanned-out stage."""
    if block_jobs < 1 or core_voxels < 16 or not voxel_um > 0:
        raise ValueError(f"block_jobs={block_jobs} (>= 1), core_voxels={core_voxels} (>= 16) and "
                         f"voxel_um={voxel_um} (> 0) out of range")
    n_blocks = block_count(shape, core_voxels)
    per_job = math.ceil(n_blocks / block_jobs)
    jobs = min(block_jobs, n_blocks)
    halo = math.ceil(halo_um / voxel_um)
    with_halo = float(min(core_voxels + 2 * halo, max(shape))) ** 3
    voxels = float(np.prod(shape, dtype=np.float64))
    cells = voxels * voxel_um**3 * costs.cells_per_um3
    block_mb = with_halo * costs.block_bytes_per_voxel / 1e6
    branches = voxels * voxel_um**3 * costs.branches_per_um3
    penetration_mb = branches**2 / 1e6  # the dense penetration matrix (bool): not in the merge's line

    def stage(name, n_jobs, work_s, mem_mb):
        return StagePlan(name, n_jobs, costs.job_start_s + work_s, mem_mb)

    return [
        stage("cells: block plan", 1, costs.plan_s, block_mb),
        stage("cells: block groups", jobs, per_job * with_halo * costs.cells_ns * 1e-9, block_mb),
        stage("cells: merge and per-cell table", 1, voxels * costs.cells_merge_ns * 1e-9,
              costs.cells_merge_mem.mb(voxels)),
        stage("shapes and contacts: block groups", jobs,
              per_job * float(core_voxels) ** 3 * costs.contacts_ns * 1e-9, block_mb),
        stage("bud-scar rings, bonds, branches", 1, voxels * costs.bonds_ns * 1e-9,
              costs.bonds_mem.mb(voxels)),
        stage("branch geometry: branch groups", block_jobs,
              cells / block_jobs * costs.geometry_ms_per_cell * 1e-3, costs.geometry_peak_mb),
        stage("tables, meshes, coordination", 1, voxels * costs.tables_ns * 1e-9,
              costs.tables_mem.mb(voxels) + penetration_mb),
    ]


def projected_wall_seconds(stages: list[StagePlan], cores: int) -> float:
    """Wall time of the stages on ``cores`` cores: each stage's jobs ``cores`` at a time."""
    if cores < 1:
        raise ValueError(f"cores={cores} must be >= 1")
    return float(sum(math.ceil(s.jobs / cores) * s.seconds_per_job for s in stages))


def projection_table(shapes: dict[str, tuple[int, int, int]], voxel_um: float, core_voxels: int,
                     cores: list[int], costs: StageCosts = MEASURED) -> pd.DataFrame:
    """Projected wall time (hours) of every stack of ``shapes`` (name -> shape) on every number of
    ``cores``, one job per core and stage, and the peak memory per job (MB)."""
    rows = []
    for name, shape in shapes.items():
        for n in cores:
            stages = plan_stages(shape, voxel_um, core_voxels, n, costs=costs)
            rows.append({"stack": name, "cores": n, "jobs_per_stage": n,
                         "wall_hours": projected_wall_seconds(stages, n) / 3600.0,
                         "serial_hours": projected_wall_seconds(plan_stages(shape, voxel_um, core_voxels, 1,
                                                                            costs=costs), 1) / 3600.0,
                         "peak_mb_per_job": max(s.mem_mb for s in stages)})
    return pd.DataFrame(rows)
