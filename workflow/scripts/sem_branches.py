"""Bonds, branches, meshes, hull penetrations and coordination numbers of the input's cells."""

from tangle import io
from tangle.script import job
from tangle.sem import BondModel
from tangle.workflow.sem import SemConfig, branch_tables, open_input

with job(snakemake, SemConfig) as ctx:
    inp, out = snakemake.input, snakemake.output
    stack = open_input(ctx.config, inp.stack)
    # with sem.block_jobs > 1 the bonds come from sem_bonds, the geometry from sem_geometry_group
    model = BondModel.load(inp.model) if "model" in inp.keys() else None
    tables = branch_tables(ctx.config, stack, inp.labels, model, out.meshes, inp.get("chain"),
                           list(inp.get("geometry", [])))
    prov = ctx.provenance(stack=stack.source, voxel_um=stack.voxel_um.tolist(), note=tables.note,
                          appearance=tables.appearance)
    # with sem.block_jobs > 1 the per-cell table is this rule's (from the contact groups' sums)
    names = ("cells",) * ("cells" in out.keys()) + ("cell_branches", "bonds", "branches", "penetrations",
                                                   "coordination")
    for name in names:
        io.write_csv(getattr(tables, name), getattr(out, name), prov)
    io.write_provenance(out.meshes, prov)
