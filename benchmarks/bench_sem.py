"""SEM pipeline benchmark: time and peak memory per stage; numba kernels against plain numpy.

Run as ``python benchmarks/bench_sem.py [--quick] [--big N] [--chain M]``; prints tables and
writes ``benchmarks/results/sem.md`` (after every section). Full run: stages on synthetic stacks
of 256^3 (64 um at 0.25 um) and 512^3 (64 um at 0.125 um); one synthetic M^3 stack at 0.25 um
(default 1024^3, a 256 um block) grown, rendered into Zarr and analysed end to end with both
stages blockwise, as the workflow runs it; the slab render of the synthetic 64 um block at M^3;
blockwise against whole-volume segmentation on an N^3 stack (default 512), tiled from the 256^3
synthetic stack (mirrored tiles) and read from Zarr on disk. ``--quick`` (a few minutes): the
rasteriser against numpy, cluster growth, the stages on a 128^3 stack and both stages blockwise
against in memory on it; it rewrites only its own section of the results file. Every run records
the machine's load average at its start and end.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
from timing import load_average

from tangle.sem import (
    BranchGeometryParams,
    ChainParams,
    SegmentParams,
    SyntheticParams,
    analyse_labels,
    branch_geometries,
    calibrate,
    coordination,
    create_zarr,
    find_cells,
    generate,
    generate_zarr,
    read_stack,
    segment_blockwise,
    segment_cells,
)
from tangle.sem.chain import bond_forest, branch_label_volume, cell_pairs
from tangle.sem.kernels_spheroids import rasterise_nearest_two, spheroid_distance
from tangle.sem.synthetic import grow_block

RESULTS = Path(__file__).parent / "results" / "sem.md"


def rss_mb() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


class Peak:
    """Peak resident memory (MB) above the level at entry, sampled every 10 ms, and wall time."""

    def __enter__(self):
        self.base = rss_mb()
        self.peak = self.base
        self.stop = False
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()
        self.t0 = time.perf_counter()
        return self

    def _run(self):
        while not self.stop:
            self.peak = max(self.peak, rss_mb())
            time.sleep(0.01)

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self.t0
        self.stop = True
        self.thread.join()
        self.peak = max(self.peak, rss_mb())
        self.extra_mb = self.peak - self.base


def numpy_rasterise(centres, axes, a, b, origin, voxel, shape, band):
    """Plain numpy peer of the rasteriser: nearest and second-nearest cell per voxel."""
    grid = np.stack(
        np.meshgrid(*[origin[k] + voxel[k] * np.arange(shape[k]) for k in range(3)], indexing="ij"),
        -1,
    ).reshape(-1, 3)
    best = np.full((len(grid), 2), band)
    lab = np.zeros((len(grid), 2), dtype=np.int32)
    for i in range(len(centres)):
        d = grid - centres[i]
        s = d @ axes[i]
        r = np.linalg.norm(d - s[:, None] * axes[i], axis=1)
        q = np.sqrt((s / a[i]) ** 2 + (r / b[i]) ** 2)
        g = np.sqrt((s / a[i] ** 2) ** 2 + (r / b[i] ** 2) ** 2) / np.maximum(q, 1e-12)
        dist = np.where(q < 1e-12, -b[i], (q - 1.0) / np.maximum(g, 1e-300))
        first = dist < best[:, 0]
        second = ~first & (dist < best[:, 1])
        best[first, 1], lab[first, 1] = best[first, 0], lab[first, 0]
        best[first, 0], lab[first, 0] = dist[first], i + 1
        best[second, 1], lab[second, 1] = dist[second], i + 1
    return lab[:, 0].reshape(shape), best[:, 0].reshape(shape)


def bench_kernel(lines):
    rng = np.random.default_rng(0)
    n, side = 60, 24.0
    centres = rng.uniform(0, side, (n, 3))
    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    a = rng.uniform(4, 7, n)
    b = a / 2.85
    voxel = np.full(3, 0.25)
    origin = np.full(3, 0.125)
    shape = np.array([96, 96, 96])
    spheroid_distance(1.0, 1.0, 2.0, 1.0)
    rasterise_nearest_two(centres[:2], axes[:2], a[:2], b[:2], origin, voxel, shape, 1.0)
    t0 = time.perf_counter()
    lab, d1, _, _ = rasterise_nearest_two(centres, axes, a, b, origin, voxel, shape, 1.0)
    t_numba = time.perf_counter() - t0
    t0 = time.perf_counter()
    lab_np, d_np = numpy_rasterise(centres, axes, a, b, origin, voxel, tuple(shape), 1.0)
    t_numpy = time.perf_counter() - t0
    agree = float(np.mean(lab == lab_np))
    lines.append("## Rasteriser: numba kernel vs plain numpy (96^3 voxels, 60 spheroids)\n")
    lines.append("| implementation | seconds | ratio |\n| --- | --- | --- |")
    lines.append(f"| numba `rasterise_nearest_two` | {t_numba:.3f} | 1 |")
    lines.append(f"| numpy (vectorised over voxels) | {t_numpy:.3f} | {t_numpy / t_numba:.1f}x |")
    lines.append(
        f"\nlabels agree on {agree:.4%} of voxels; max |d| difference "
        f"{float(np.max(np.abs(d1 - d_np))):.1e} um\n"
    )


def bench_stages(lines, voxel_um: float, model, side_um: float = 64.0):
    params = SyntheticParams(side_um=side_um, voxel_um=(voxel_um,) * 3)
    chain = ChainParams()
    rows = []
    with Peak() as p:
        stack = generate(params, 1, 0, "bench")
    rows.append(("synthetic stack (grow + render)", p))
    with Peak() as p:
        seg = segment_cells(stack.image, stack.voxel_um, chain.segment)
    rows.append(("cells (normalise, thresholds, watershed)", p))
    with Peak() as p:
        shapes, pairs = cell_pairs(seg.labels, seg.smooth, seg.high, stack.voxel_um, chain.reach_um)
    rows.append(("contacts, bud-scar rings and features", p))
    with Peak() as p:
        bonds, branch = bond_forest(pairs, len(shapes), model)
        branch_labels = branch_label_volume(seg.labels, branch)
    rows.append(("bonds (scores + Edmonds) and branches", p))
    geometry = BranchGeometryParams()
    with Peak() as p:
        geoms = branch_geometries(branch_labels, np.bincount(branch), stack.voxel_um, geometry)
    rows.append((f"branch geometry ({len(geoms)} branches: surface, hull, alpha)", p))
    with Peak() as p:
        coordination(geoms, geometry.penetration_tol_um)
    rows.append(("coordination numbers", p))
    n = stack.image.shape[0]
    lines.append(f"## Stages on a {n}^3 stack ({side_um:g} um at {voxel_um} um, {len(stack.cells)} cells)\n")
    lines.append("| stage | seconds | peak extra memory (MB) |\n| --- | --- | --- |")
    for name, p in rows:
        lines.append(f"| {name} | {p.seconds:.1f} | {p.extra_mb:.0f} |")
    lines.append("")
    return stack


def bench_growth(lines, side_um: float):
    """Cluster growth (budding with steric rejection, attempts in numba) of one synthetic block."""
    params = SyntheticParams(side_um=side_um)
    grow_block(SyntheticParams(side_um=16.0), 1, 0, "bench-warm")  # compile the kernels
    with Peak() as p:
        cells, _ = grow_block(params, 1, 0, "bench")
    lines.append(f"## Cluster growth of one {side_um:g} um block (plus a cell-length margin)\n")
    lines.append(f"{cells.n} cells in {p.seconds:.1f} s ({cells.n / p.seconds:.0f} cells/s), peak extra "
                 f"memory {p.extra_mb:.0f} MB\n")


def bench_two_stages(lines, stack, model, core: int):
    """find_cells + analyse_labels in memory and blockwise on one stack (Zarr on disk)."""
    chain, geometry = ChainParams(), BranchGeometryParams()
    rows, tables = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        src = create_zarr(Path(tmp) / "image.zarr", stack.image.shape, np.uint8, stack.voxel_um)
        src[...] = stack.image
        image = read_stack(Path(tmp) / "image.zarr")
        for memory in (True, False):
            labels = create_zarr(Path(tmp) / f"labels_{memory}.zarr", image.shape, np.int32, image.voxel_um)
            with Peak() as p1:
                _, record = find_cells(image, labels, chain.segment, in_memory=memory, core_voxels=core)
            with Peak() as p2:
                found = analyse_labels(labels, image, record, model, chain.reach_um, geometry,
                                       in_memory=memory, core_voxels=core)
            name = "in memory" if memory else f"blockwise ({core}^3 cores)"
            rows.append((name, p1, p2, record.n_cells, len(found.geoms)))
            tables[memory] = found.table
    same = tables[True][["branch", "cells", "z"]].equals(tables[False][["branch", "cells", "z"]])
    n = stack.image.shape[0]
    lines.append(f"## Both stages on one {n}^3 stack, in memory and blockwise (Zarr on disk)\n")
    lines.append("| path | cells: s | cells: MB | branches: s | branches: MB | cells | branches |\n"
                 "| --- | --- | --- | --- | --- | --- | --- |")
    for name, p1, p2, n_cells, n_branches in rows:
        lines.append(f"| {name} | {p1.seconds:.1f} | {p1.extra_mb:.0f} | {p2.seconds:.1f} | "
                     f"{p2.extra_mb:.0f} | {n_cells} | {n_branches} |")
    lines.append(f"\nbranch tables (branch, cells, z) {'equal' if same else 'DIFFERENT'} on both paths "
                 "(the blockwise cells come from overlapping blocks, so they may differ where a cell "
                 "meets a block face)\n")


def tiled_stack(folder: Path, n: int, tile):
    """An n^3 uint8 Zarr stack of mirrored copies of ``tile`` (0.25 um voxels)."""
    src = create_zarr(folder / "big.zarr", (n, n, n), np.uint8, (0.25,) * 3)
    t = tile.shape[0]
    for i in range(0, n, t):
        for j in range(0, n, t):
            for k in range(0, n, t):
                flip = tile[:: (-1) ** (i // t), :: (-1) ** (j // t), :: (-1) ** (k // t)]
                src[i : i + t, j : j + t, k : k + t] = flip[: n - i, : n - j, : n - k]
    return read_stack(folder / "big.zarr")


def bench_end_to_end(lines, n: int, voxel_um: float, core: int, model):
    """One synthetic n^3 stack at ``voxel_um`` rendered into Zarr, then both workflow stages
    blockwise (find_cells, analyse_labels), as the workflow runs a stack larger than
    ``sem.max_in_memory_voxels``."""
    chain = ChainParams()
    geometry = BranchGeometryParams()
    params = SyntheticParams(side_um=n * voxel_um, voxel_um=(voxel_um,) * 3)
    rows = []

    def done(name, p):
        rows.append((name, p))
        print(f"{name}: {p.seconds:.1f} s, {p.extra_mb:.0f} MB", flush=True)

    with tempfile.TemporaryDirectory(dir=Path(__file__).parent) as tmp:
        with Peak() as p:
            truth = generate_zarr(params, 1, 0, "bench", Path(tmp) / "image.zarr", Path(tmp) / "truth.zarr")
        done(f"synthetic stack (grow {len(truth.grown.centre)} cells + slab render into Zarr)", p)
        stack = read_stack(Path(tmp) / "image.zarr")
        labels = create_zarr(Path(tmp) / "labels.zarr", stack.shape, np.int32, stack.voxel_um)
        with Peak() as p:
            _, record = find_cells(stack, labels, chain.segment, in_memory=False, core_voxels=core)
        done(f"cells, blockwise ({record.n_cells} cells; {len(truth.cells)} true)", p)
        with Peak() as p:
            found = analyse_labels(labels, stack, record, model, chain.reach_um, geometry, in_memory=False,
                                   core_voxels=core)
        done(f"contacts, bonds, branches, branch geometry and coordination, blockwise "
             f"({len(found.chain.pairs)} contacts, {len(found.chain.bonds)} bonds, {len(found.geoms)} "
             f"branches, mean z {found.table.z.mean():.2f})", p)
    lines.append(
        f"## End to end on one synthetic {n}^3 stack ({n * voxel_um:g} um at {voxel_um:g} um; "
        f"blocks of {core}^3, Zarr on disk)\n"
    )
    lines.append("| stage | seconds | peak extra memory (MB) |\n| --- | --- | --- |")
    for name, p in rows:
        lines.append(f"| {name} | {p.seconds:.1f} | {p.extra_mb:.0f} |")
    lines.append(
        f"\ntotal {sum(p.seconds for _, p in rows) / 60:.1f} min; peak extra memory of any stage "
        f"{max(p.extra_mb for _, p in rows):.0f} MB (a whole {n}^3 int32 label volume alone is "
        f"{4 * n**3 / 2**20:.0f} MB)\n"
    )


def bench_render_blockwise(lines, n: int):
    """The synthetic 64 um block at 64 / n um voxels, rendered in z-slabs straight into Zarr."""
    params = SyntheticParams(side_um=64.0, voxel_um=(64.0 / n,) * 3)
    with tempfile.TemporaryDirectory() as tmp:
        with Peak() as p:
            stack = generate_zarr(params, 1, 0, "bench", Path(tmp) / "image.zarr", Path(tmp) / "labels.zarr")
    lines.append(
        f"## Synthetic stack rendered in z-slabs into Zarr: {n}^3 (64 um at {64.0 / n:g} um, "
        f"{len(stack.cells)} cells, slabs of about 3e7 voxels)\n"
    )
    lines.append("| stage | seconds | peak extra memory (MB) |\n| --- | --- | --- |")
    lines.append(f"| synthetic stack (grow + slab render into Zarr) | {p.seconds:.1f} | {p.extra_mb:.0f} |")
    lines.append(
        f"\nthe in-memory render holds the whole {n}^3 image and labels plus float temporaries "
        f"(10.6 GB at 512^3); the slab render writes the same pixels (tests/sem/test_synthetic.py)\n"
    )


def bench_big(lines, n: int, tile, core: int):
    """Blockwise (Zarr in, Zarr out) against whole-volume segmentation of one tiled n^3 stack."""
    with tempfile.TemporaryDirectory() as tmp:
        stack = tiled_stack(Path(tmp), n, tile)
        out = create_zarr(Path(tmp) / "labels.zarr", (n, n, n), np.int32, (0.25,) * 3)
        with Peak() as blockwise:
            cells = segment_blockwise(stack, out, SegmentParams(), core_voxels=core).n_cells
        with Peak() as whole:
            whole_cells = int(segment_cells(stack.read(), stack.voxel_um, SegmentParams()).labels.max())
    n_blocks = int(np.ceil(n / core)) ** 3
    lines.append(
        f"## Cell segmentation of a {n}^3 stack ({n**3 / 2**20:.0f} MiB uint8, tiled from the "
        f"256^3 stack): blockwise ({n_blocks} blocks of {core}^3 + 14 um halo, Zarr on disk) vs "
        "whole volume in memory\n"
    )
    lines.append("| method | cells | seconds | peak extra memory (MB) |\n| --- | --- | --- | --- |")
    lines.append(f"| blockwise | {cells} | {blockwise.seconds:.1f} | {blockwise.extra_mb:.0f} |")
    lines.append(f"| whole volume | {whole_cells} | {whole.seconds:.1f} | {whole.extra_mb:.0f} |")
    per_voxel = blockwise.seconds / n**3
    lines.append(
        f"\nblockwise peak memory is set by the block, not the stack; at the measured "
        f"{per_voxel * 1e9:.0f} ns per voxel a 1024^3 stack takes about "
        f"{per_voxel * 1024**3 / 60:.0f} min at the same peak memory (whole volume would need "
        f"about {whole.extra_mb * (1024 / n) ** 3 / 1024:.0f} GB)\n"
    )


QUICK_BEGIN, QUICK_END = "<!-- quick run: written by bench_sem.py --quick -->", "<!-- end of quick run -->"
# the group-job section, written by bench_sem_jobs.py
JOBS_SECTION = ("<!-- group jobs: written by bench_sem_jobs.py -->", "<!-- end of group jobs -->")


def kept_sections() -> str:
    """The sections of the results file that other benchmarks write (between their markers), which
    a full run keeps."""
    text = RESULTS.read_text() if RESULTS.is_file() else ""
    begin, end = JOBS_SECTION
    if begin not in text:
        return ""
    return "\n" + begin + text.split(begin, 1)[1].split(end, 1)[0] + end + "\n"


def replace_section(path: Path, begin: str, end: str, lines: list[str]) -> str:
    """Put ``lines`` between the markers ``begin`` and ``end`` of the results file ``path``
    (replacing what was there, or appended), keeping the rest of the file."""
    block = "\n".join([begin, *lines, end])
    text = path.read_text() if path.is_file() else "# SEM pipeline benchmark\n"
    if begin in text:
        head, rest = text.split(begin, 1)
        text = head + block + rest.split(end, 1)[1]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    path.write_text(text)
    return block


def write_quick(lines: list[str]) -> str:
    """Put the quick run's section into the results file, keeping the full run's sections."""
    return replace_section(RESULTS, QUICK_BEGIN, QUICK_END, lines)


def quick(core: int) -> None:
    start = load_average()
    t0 = time.perf_counter()
    lines = ["## Quick run\n", f"Machine: {os.cpu_count()} cores (load below), one thread "
             "(NUMBA_NUM_THREADS=1 recommended); numba kernels compiled before timing.\n"]
    model_params = SyntheticParams(side_um=32.0, voxel_um=(0.5,) * 3)
    model = calibrate([generate(model_params, 1, i, "bench-cal") for i in range(2)], ChainParams())
    bench_kernel(lines)
    bench_growth(lines, 48.0)
    stack = bench_stages(lines, 0.5, model)
    bench_two_stages(lines, stack, model, core)
    lines.append(f"\nquick run {(time.perf_counter() - t0) / 60:.1f} min; load average (1, 5, 15 min) "
                 f"at start {start}, at end {load_average()}\n")
    print(write_quick(lines))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a short run (a few minutes)")
    ap.add_argument("--big", type=int, default=512, help="side of the blockwise stack (0 = skip)")
    ap.add_argument(
        "--chain", type=int, default=1024, help="side of the synthetic stack run end to end (0 = skip)"
    )
    ap.add_argument("--core", type=int, default=192, help="core side of the blockwise blocks")
    args = ap.parse_args()
    if args.quick:
        quick(min(args.core, 48))
        return
    start = load_average()
    lines = [
        "# SEM pipeline benchmark\n",
        "Machine: 2 cores, one thread (NUMBA_NUM_THREADS=1, OMP_NUM_THREADS=1); numba kernels "
        "compiled before timing. Peak extra memory = peak resident memory above the level at the "
        f"start of the stage. Load average (1, 5, 15 min) at the start: {start}.\n",
    ]

    kept = kept_sections()

    def write():
        text = "\n".join(lines)
        RESULTS.parent.mkdir(parents=True, exist_ok=True)
        RESULTS.write_text(text + "\n" + kept)
        return text

    model_params = SyntheticParams(side_um=40.0, voxel_um=(0.25,) * 3)
    model = calibrate([generate(model_params, 1, i, "bench-cal") for i in range(2)], ChainParams())
    bench_kernel(lines)
    bench_growth(lines, 64.0)
    tile = bench_stages(lines, 0.25, model).image
    write()
    if args.chain:
        bench_end_to_end(lines, args.chain, 0.25, args.core, model)
        write()
        bench_render_blockwise(lines, args.chain)
        write()
    bench_stages(lines, 0.125, model)
    write()
    if args.big:
        bench_big(lines, args.big, tile, args.core)
    lines.append(f"\nload average at the end: {load_average()}\n")
    print(write())


if __name__ == "__main__":
    main()
