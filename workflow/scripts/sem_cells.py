"""The preflight of the input stack, then its cells: Zarr labels, a TIFF export, the per-cell table
(written by sem_branches when sem.block_jobs > 1) and a slice check."""

from tangle import io
from tangle.script import job
from tangle.workflow.sem import SemConfig, export_labels, open_input, segment_input, slices_figure

with job(snakemake, SemConfig) as ctx:
    out = snakemake.output
    stack = open_input(ctx.config, snakemake.input.stack)
    # the preflight first: may stop here; with sem.block_jobs > 1 the cell groups are merged
    found = segment_input(ctx.config, ctx.seed, stack, out.labels, snakemake.input.get("plan"),
                          list(snakemake.input.get("groups", [])))
    export_labels(found.labels, out.tiff, stack)
    prov = ctx.provenance(stack=stack.source, voxel_um=stack.voxel_um.tolist(), cells=found.record.n_cells,
                          appearance=found.record.appearance.as_dict(), preflight=found.preflight)
    if found.cells is not None:  # merged cell groups: sem_branches writes the table
        io.write_csv(found.cells, out.cells, prov)
    for path in (out.labels, out.tiff):
        io.write_provenance(path, prov)
    io.save_figure(slices_figure(stack, found.labels, found.record.appearance.describe()), [out.slices], prov)
