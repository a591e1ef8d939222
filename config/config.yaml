# tangle default configuration: the paper's scale. Every key is described in config/README.md.
# Toy scale for tests and CI: add `--configfile config/smoke.yaml` (it overrides sizes only).
seed: 20240611
