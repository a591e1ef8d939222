"""Surfaces, convex hulls and alpha shapes of one group's share of the kept branches."""

from tangle import io
from tangle.script import job
from tangle.workflow.sem import SemConfig, geometry_input_group

with job(snakemake, SemConfig) as ctx:
    group = int(snakemake.wildcards.group)
    inp = snakemake.input
    n = geometry_input_group(ctx.config, inp.labels, inp.chain, group, snakemake.output.geometry)
    io.write_provenance(snakemake.output.geometry, ctx.provenance(group=group, branches=n))
