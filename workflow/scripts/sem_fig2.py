"""Draw Figure 2 panels b (entangled branches in 3D) and f (coordination numbers)."""

from pathlib import Path

from tangle import io
from tangle.figures import fig2
from tangle.script import job

with job(snakemake) as ctx:  # noqa: F821 (injected by Snakemake)
    inp = snakemake.input  # noqa: F821
    synthetic = bool(snakemake.params.synthetic)  # noqa: F821
    fig = fig2.draw(
        io.read_csv(inp.coordination),
        io.read_csv(inp.selection),
        Path(inp.meshes),
        io.read_csv(inp.quality),
        synthetic=synthetic,
    )
    io.save_figure(fig, list(snakemake.output), ctx.provenance(), "Figure 2")  # noqa: F821
