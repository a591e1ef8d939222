# Toy-scale override used by the tests and CI: `snakemake --cores 2 --configfile config/smoke.yaml`.
# Only sizes change (grids, replicate counts, stack sizes); the science keys stay at their defaults.
seed: 20240611
