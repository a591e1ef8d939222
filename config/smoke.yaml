# Toy-scale override used by the tests and CI: `snakemake --cores 2 --configfile config/smoke.yaml`.
# Only sizes change (grids, replicate counts, stack sizes); the science keys stay at their defaults.
seed: 20240611

trees:
  n_grown: 4
  n_agitated: 3
  n_trajectories: 3
  kicks_per_cycle: [5, 10]
  cycles: 3
  block_size: 4
  accuracy:
    n_instances: 1
    n_branchings: 4
    reference_line_units: 0.4
  phase:
    lambdas: [3, 5]
    thetas_deg: [90]
    branchings: [3, 5]
    n_instances: 3
    chosen: [[3, 90], [5, 90]]

sem:
  side_um: 32.0
  synthetic_voxel_um: 0.5
  calibration_stacks: 1
  calibration_side_um: 32.0
  quality_stacks: 2
  accuracy_voxel_um: [0.5, 1.0]
  accuracy_side_um: 32.0
