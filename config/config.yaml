# tangle default configuration: the paper's scale. Every key is described in config/README.md.
# Toy scale for tests and CI: add `--configfile config/smoke.yaml` (it overrides sizes only).
seed: 20240611

# Branched-tree growth ensembles (Figure 3, S3, S4); lengths in simulation units.
trees:
  growth:
    branch_length_diameters: 4.0
    branching_angle_deg: 45.0
    n_branchings: 4
    diameter_units: 2.75
    disk_points: 12
    retreat_units: 0.5
  seed_distance_units: 50.0
  n_grown: 134
  n_agitated: 188
  n_trajectories: 300
  kicks_per_cycle: [25, 100]
  cycles: 25
  rules: [deflect90, die, deflect45]
  block_size: 25
  accuracy:
    n_instances: 2
    n_branchings: 6
    reference_line_units: 0.2
  push:
    start_separation_units: 250.0
    control_separation_units: 192.2
    voxel_units: 1.0
    translation_units: 2.0
    rotation_deg: 2.0
    temperature_units3: 10.0
    push_step_units: 0.5
  phase:
    lambdas: [2, 3, 4, 5, 6]
    thetas_deg: [15, 30, 45, 60, 75, 90, 120, 150, 180]
    branchings: [3, 4, 5, 6]
    first_branchings: 4
    n_instances: 100
    chosen: [[2, 15], [3, 45], [4, 90], [5, 120], [6, 60]]
    drag:
      step_units: 2.0
      voxel_units: 1.0
      supersample: 2
      stop_when_entangled: true

# SEM pipeline (Figure 2b, 2f); lengths in um. input: "synthetic" or the path of your own stack.
sem:
  input: synthetic
  dataset: ""
  voxel_um: []
  side_um: 64.0
  synthetic_voxel_um: 0.25
  packing: 0.38
  branch_cells: 20.0
  cells_per_cluster: 150.0
  calibration_stacks: 2
  calibration_side_um: 48.0
  quality_stacks: 10
  accuracy_voxel_um: [0.25, 0.5, 0.75]
  accuracy_side_um: 40.0
  smooth_um: 0.2
  marker_depth_um: 0.8
  min_cell_volume_um3: 8.0
  max_foreground: 0.9
  reach_um: 0.75
  remesh_um: 1.0
  alpha_um: 3.0
  penetration_tol_um: 0.25
  min_branch_cells: 5
