"""Score the SEM chain against the ground truth of one synthetic stack."""

from tangle import io
from tangle.script import job
from tangle.sem.bonds import BondModel
from tangle.sem.jobs import quality_step
from tangle.sem.settings import SemSettings

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    settings = SemSettings.from_config(snakemake.params.sem)  # noqa: F821
    model = BondModel.load(snakemake.input.model)  # noqa: F821
    replicate = int(snakemake.wildcards.replicate)  # noqa: F821
    table = quality_step(settings, ctx.seed, replicate, model)
    io.write_csv(table, snakemake.output.table, ctx.provenance(settings, replicate=replicate))  # noqa: F821
