"""SEM stacks of snowflake-yeast clusters -> cells -> mother-daughter bonds -> branches ->
meshes, convex hulls, alpha shapes -> coordination numbers (Figure 2b, 2f).

Modules: ``cluster`` (budding growth, fracture), ``render`` (SBF-SEM look), ``synthetic`` (stacks
with ground truth), ``stack_io`` (TIFF/HDF5/Zarr), ``segment`` (cells), ``blocks`` (stacks larger
than memory), ``contacts`` (contact features), ``bonds`` (calibrated scores, optimal branching),
``chain`` (the whole chain, calibration), ``branches`` (surfaces, hulls, coordination),
``quality`` (metrics against ground truth), ``analysis`` and ``jobs`` (workflow steps),
``settings`` (the ``sem:`` config section); numba kernels in ``_kernels``.
"""
