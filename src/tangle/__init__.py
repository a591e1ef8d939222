"""tangle: entanglement in growing, branching organisms.

A library of small, fast, tested pieces (mean-field growth model, rigid-body engine, tree growth,
SEM segmentation) and the Snakemake workflow in the repository's ``workflow/`` folder that uses them
to reproduce every computational result of "Entanglement in living systems".
"""

__version__ = "0.1.0"
