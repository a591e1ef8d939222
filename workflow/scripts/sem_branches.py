"""Cells, bonds, branches, meshes and coordination numbers of the input stack."""

from tangle import io
from tangle.script import job
from tangle.sem.bonds import BondModel
from tangle.sem.jobs import branches_step, open_input
from tangle.sem.settings import SemSettings

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    settings = SemSettings.from_config(snakemake.params.sem)  # noqa: F821
    stack = open_input(settings, snakemake.input.stack)  # noqa: F821
    model = BondModel.load(snakemake.input.model)  # noqa: F821
    out = snakemake.output  # noqa: F821
    tables = branches_step(settings, ctx.seed, stack, model, out.meshes)
    prov = ctx.provenance(settings, voxel_um=stack.voxel_um.tolist(), stack=stack.source)
    for table, path in zip(
        tables, (out.cells, out.bonds, out.branches, out.coordination, out.selection), strict=True
    ):
        io.write_csv(table, path, prov)
