"""The cells owned by one group of blocks of the input stack (a Zarr group of per-block crops)."""

from tangle import io
from tangle.script import job
from tangle.workflow.sem import SemConfig, open_input, segment_input_group

with job(snakemake, SemConfig) as ctx:
    group = int(snakemake.wildcards.group)
    stack = open_input(ctx.config, snakemake.input.stack)
    cells = segment_input_group(ctx.config, stack, snakemake.input.plan, group, snakemake.output.cells)
    io.write_provenance(snakemake.output.cells, ctx.provenance(stack=stack.source, group=group, cells=cells))
