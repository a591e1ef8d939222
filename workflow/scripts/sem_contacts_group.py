"""Moment and contact face sums of one group of blocks of the label volume."""

from tangle import io
from tangle.script import job
from tangle.workflow.sem import SemConfig, contacts_input_group, open_input

with job(snakemake, SemConfig) as ctx:
    group = int(snakemake.wildcards.group)
    stack = open_input(ctx.config, snakemake.input.stack)
    contacts_input_group(ctx.config, stack, snakemake.input.labels, group, snakemake.output.sums)
    io.write_provenance(snakemake.output.sums, ctx.provenance(stack=stack.source, group=group))
