"""The preflight of the input stack, then its block plan (gains, appearance, thresholds, block
grid) for the group jobs of sem_cells_group."""

from tangle import io
from tangle.script import job
from tangle.workflow.sem import SemConfig, open_input, plan_input_blocks

with job(snakemake, SemConfig) as ctx:
    stack = open_input(ctx.config, snakemake.input.stack)
    summary = plan_input_blocks(ctx.config, ctx.seed, stack, snakemake.output.plan)
    io.write_provenance(snakemake.output.plan, ctx.provenance(stack=stack.source, **summary))
