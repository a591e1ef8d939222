"""SEM pipeline benchmark: time and peak memory per stage; numba kernels against plain numpy.

Run as ``python benchmarks/bench_sem.py [--big N] [--chain M]``; prints tables and writes
``benchmarks/results/sem.md`` (after every section). Stages on synthetic stacks of 256^3 (64 um at
0.25 um) and 512^3 (64 um at 0.125 um); one synthetic M^3 stack at 0.25 um (default 1024^3, a
256 um block) grown, rendered into Zarr and analysed end to end with every stage blockwise, and
the slab render of the synthetic 64 um block at M^3; blockwise against whole-volume segmentation
on an N^3 stack (default 512), tiled from the 256^3 synthetic stack (mirrored tiles) and read from
Zarr on disk.
"""

from __future__ import annotations

import argparse
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from tangle.sem._kernels import rasterise_nearest_two, spheroid_distance
from tangle.sem.blocks import segment_blockwise
from tangle.sem.blockwise_chain import scan_labels
from tangle.sem.bonds import branches, optimal_bonds
from tangle.sem.branches import (
    BranchGeometryParams,
    branch_geometries,
    branch_geometries_from_crops,
    coordination,
)
from tangle.sem.chain import ChainParams, calibrate
from tangle.sem.contacts import cell_shapes, contacts, pair_features, with_ring_brightness
from tangle.sem.segment import SegmentParams, segment_cells
from tangle.sem.stack_io import create_zarr, read_stack
from tangle.sem.synthetic import SyntheticParams, generate, generate_zarr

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


def bench_stages(lines, voxel_um: float, model):
    params = SyntheticParams(side_um=64.0, voxel_um=(voxel_um,) * 3)
    rows = []
    with Peak() as p:
        stack = generate(params, 1, 0, "bench")
    rows.append(("synthetic stack (grow + render)", p))
    with Peak() as p:
        seg = segment_cells(stack.image, stack.voxel_um, SegmentParams())
    rows.append(("cells (normalise, thresholds, watershed)", p))
    with Peak() as p:
        voxel = np.array(stack.voxel_um)
        shapes = cell_shapes(seg.labels, voxel)
        table = contacts(seg.labels, seg.smooth, seg.high, voxel)
        table = with_ring_brightness(table, shapes, seg.smooth, voxel, seg.high)
        pairs = pair_features(table, shapes)
    rows.append(("contacts, bud-scar rings and features", p))
    with Peak() as p:
        bonds = optimal_bonds(model.edge_weights(pairs))
        branch = branches(len(shapes), bonds)
        lut = np.concatenate([[0], branch + 1]).astype(np.int32)
        branch_labels = lut[seg.labels]
    rows.append(("bonds (scores + Edmonds) and branches", p))
    geometry = BranchGeometryParams()
    with Peak() as p:
        geoms = branch_geometries(branch_labels, np.bincount(branch), stack.voxel_um, geometry)
    rows.append((f"branch geometry ({len(geoms)} branches: surface, hull, alpha)", p))
    with Peak() as p:
        coordination(geoms, geometry.penetration_tol_um)
    rows.append(("coordination numbers", p))
    n = stack.image.shape[0]
    lines.append(f"## Stages on a {n}^3 stack (64 um at {voxel_um} um, {len(stack.cells)} cells)\n")
    lines.append("| stage | seconds | peak extra memory (MB) |\n| --- | --- | --- |")
    for name, p in rows:
        lines.append(f"| {name} | {p.seconds:.1f} | {p.extra_mb:.0f} |")
    lines.append("")
    return stack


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
    """One synthetic n^3 stack at ``voxel_um`` rendered into Zarr, then every stage of the
    blockwise chain on it, as the workflow runs a stack larger than ``sem.max_in_memory_voxels``."""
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
            seg = segment_blockwise(stack, labels, chain.segment, core_voxels=core)
        done(f"cells, blockwise ({seg.n_cells} cells; {len(truth.cells)} true)", p)
        with Peak() as p:
            scan = scan_labels(
                labels,
                stack.data,
                seg.gains,
                seg.high,
                stack.voxel_um,
                seg.n_cells,
                chain.segment.smooth_um,
                chain.reach_um,
                core,
            )
            pairs = pair_features(scan.contacts, scan.shapes)
        done(f"shapes, contacts and features, blockwise ({len(pairs)} contacts)", p)
        with Peak() as p:
            bonds = optimal_bonds(model.edge_weights(pairs))
            branch = branches(len(scan.shapes), bonds)
        done(f"bonds (scores + Edmonds) and branches ({len(bonds)} bonds)", p)
        with Peak() as p:
            geoms = branch_geometries_from_crops(labels, branch, scan.cell_box, stack.voxel_um, geometry)
        done(f"branch geometry from crops ({len(geoms)} branches: surface, hull, alpha)", p)
        with Peak() as p:
            z = coordination(geoms, geometry.penetration_tol_um)
        done(f"coordination numbers (mean z {z.mean():.2f})", p)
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--big", type=int, default=512, help="side of the blockwise stack (0 = skip)")
    ap.add_argument(
        "--chain", type=int, default=1024, help="side of the synthetic stack run end to end (0 = skip)"
    )
    ap.add_argument("--core", type=int, default=192, help="core side of the blockwise blocks")
    args = ap.parse_args()
    lines = [
        "# SEM pipeline benchmark\n",
        "Machine: 2 cores, one thread (NUMBA_NUM_THREADS=1, OMP_NUM_THREADS=1); numba kernels "
        "compiled before timing. Peak extra memory = peak resident memory above the level at the "
        "start of the stage.\n",
    ]

    def write():
        text = "\n".join(lines)
        RESULTS.parent.mkdir(parents=True, exist_ok=True)
        RESULTS.write_text(text + "\n")
        return text

    model_params = SyntheticParams(side_um=40.0, voxel_um=(0.25,) * 3)
    model = calibrate([generate(model_params, 1, i, "bench-cal") for i in range(2)], ChainParams())
    bench_kernel(lines)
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
    print(write())


if __name__ == "__main__":
    main()
