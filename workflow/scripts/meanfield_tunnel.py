"""Figure 4a bottom: a cluster growing through a grown, frozen barrier."""

from tangle import io
from tangle.meanfield.study import MeanFieldStudy, tunnel_panel
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    study = MeanFieldStudy.from_config(snakemake.params.meanfield)  # noqa: F821
    io.write_csv(tunnel_panel(study), snakemake.output.profiles, ctx.provenance(study))  # noqa: F821
