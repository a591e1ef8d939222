"""Cell shapes and contacts merged from the contact groups, bud-scar rings, bonds and branches."""

from tangle import io
from tangle.script import job
from tangle.sem import BondModel
from tangle.workflow.sem import SemConfig, bonds_input, open_input

with job(snakemake, SemConfig) as ctx:
    inp = snakemake.input
    stack = open_input(ctx.config, inp.stack)
    summary = bonds_input(ctx.config, stack, inp.labels, BondModel.load(inp.model), list(inp.sums),
                          snakemake.output.chain)
    io.write_provenance(snakemake.output.chain, ctx.provenance(stack=stack.source, **summary))
