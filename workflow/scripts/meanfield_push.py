"""Figure 4a top: two grown clusters pushed together until their sum first reaches phi_max."""

from tangle import io
from tangle.meanfield.study import MeanFieldStudy, push_panel
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    study = MeanFieldStudy.from_config(snakemake.params.meanfield)  # noqa: F821
    profiles, summary = push_panel(study)
    prov = ctx.provenance(study)
    io.write_csv(profiles, snakemake.output.profiles, prov)  # noqa: F821
    io.write_csv(summary, snakemake.output.summary, prov)  # noqa: F821
