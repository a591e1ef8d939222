# tangle default configuration: the paper's scale. Every key is described in config/README.md.
# Toy scale for tests and CI: add `--configfile config/smoke.yaml` (it overrides sizes only).
seed: 20240611
# 'paper' here; config/smoke.yaml sets 'toy', which every figure title and the report then say
scale: paper

# Branched-tree growth ensembles (Figure 3, S3, S4); lengths in simulation units.
trees:
  growth:
    branch_length_diameters: 4.0
    branching_angle_deg: 45.0
    n_branchings: 4
    diameter_units: 2.75
    disk_points: 12
    retreat_units: 0.5
    rule: deflect90
    max_tips: 0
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
    alpha_units: 0.0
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
      estimator: sharpened

# SEM pipeline (Figure 2b, 2f); lengths in um. input: "synthetic" or the path of your own stack.
sem:
  input: synthetic
  dataset: ""
  voxel_um: []
  appearance: auto
  resin: auto
  cell_volume_um3: 110.0
  side_um: 64.0
  synthetic_voxel_um: 0.25
  synthetic_appearance: bright_walls
  synthetic_resin: dark
  artefacts:
    slice_gain_sd: 0.0
    slice_offset_sd: 0.0
    lateral_drift_um: 0.0
    streaks_per_slice: 0.0
    streak_amplitude: 0.3
    streak_length_um: 4.0
    knife_marks: 0
    knife_mark_amplitude: 0.1
    knife_mark_um: 0.3
  packing: 0.38
  branch_cells: 20.0
  cells_per_cluster: 150.0
  calibration_stacks: 4
  calibration_side_um: 48.0
  quality_stacks: 10
  accuracy_voxel_um: [0.25, 0.5, 0.75]
  accuracy_side_um: 40.0
  accuracy_appearances: [bright_walls on dark resin, bright_walls on bright resin, dark_walls on bright resin,
                         dark_walls on dark resin, filled on dark resin, filled on bright resin]
  accuracy_artefacts:
    slice_gain_sd: 0.05
    slice_offset_sd: 0.03
    lateral_drift_um: 0.05
    streaks_per_slice: 0.5
    streak_amplitude: 0.3
    streak_length_um: 4.0
    knife_marks: 4
    knife_mark_amplitude: 0.1
    knife_mark_um: 0.3
  smooth_um: 0.2
  marker_depth_um: 0.8
  min_cell_volume_um3: 8.0
  max_foreground: 0.9
  neck_ratio: 0.85
  wall_um: 0.25
  slice_gains: auto
  reach_um: 0.75
  remesh_um: 1.0
  alpha_um: 3.0
  penetration_tol_um: 0.25
  min_branch_cells: 5
  max_in_memory_voxels: 2.7e+8
  block_jobs: 1
  block_voxels: 192
  plan_cores: [16, 64, 256]

# radial mean-field model (Figure 4a, 4b; units and meaning in config/README.md ## meanfield)
meanfield:
  growth_rate: 1.0
  diffusivity: 0.01
  phi_s: 0.3
  phi_max: 0.5
  radius: 2.5
  n_cells: 2000
  dt_time_units: 0.08
  growth_dt_time_units: 0.01
  start_ramp_time_units: 1.0
  implicit_diffusivity: true
  seed_radius: 0.05
  seed_density: 0.01
  barrier_centre: 1.0
  probe_offset: 0.05
  threshold_fraction: 0.1
  t_max_time_units: 200.0
  min_cells_per_decay_length: 4.0
  extrapolate_dt: true
  dt_levels: 3
  extrapolate_h: true
  coarsen_per_case: true
  barrier_densities: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.47, 0.49, 0.495, 0.499]
  barrier_widths: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
  centre_fraction: 0.99
  push_radius: 5.0
  push_n_cells: 2500
  push_positions: 5
  fig4a_barrier_seed_radius: 0.15
  fig4a_barrier_seed_density: 0.25
  fig4a_barrier_centre_fraction: 0.9
  fig4a_t_max_time_units: 40.0
  fig4a_snapshots: 9
  divergence_densities: [0.45, 0.47, 0.49, 0.495, 0.499, 0.4995, 0.4999]
  divergence_widths: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
  divergence_width: 0.3
  divergence_n_cells: 10000
  divergence_t_max_time_units: 1000.0
  accuracy_density: 0.49
  accuracy_width: 0.3
  accuracy_n_cells: [250, 500, 1000, 2000, 4000]
  accuracy_dt_time_units: [0.32, 0.16, 0.08, 0.04, 0.02]
  accuracy_reference_n_cells: 8000


# tree growth through porous blocks (Figure 4c, 4d; units and meaning in config/README.md ## porous)
porous:
  edge_voxels: 128
  target_packing: 0.38
  diameter_voxels: 4.0
  widths_voxels: [16, 32, 64, 128]
  densities: [0.0, 0.1, 0.2, 0.3, 0.38, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9]
  cubic_kernels: []
  n_runs: 96
  block_size: 24
  normalise: free
  sd_width_voxels: 128
  growth:
    branch_length_diameters: 4.0
    branching_angle_deg: 45.0
    diameter_units: 2.75
    retreat_units: 0.5
    rule: deflect90
    max_tips: 500
    prune: random
    retreat: admissible
    entry: random
    max_steps: 8000
  percolation:
    sizes_voxels: [32, 64, 128]
    max_tiles: 12
  panel_c:
    example_density: 0.38
    example_width_voxels: 128
    gallery_densities: [0.02, 0.12, 0.23]
    gallery_edge_voxels: 48
  accuracy:
    density: 0.6
    width_voxels: 64
    n_runs: 48
    caps: [100, 250, 500, 1000]
    reference_cap: 2000
    voxel_factors: [1, 2, 4]
    ensemble_sizes: [12, 24, 48, 96]
    reference_n_runs: 384

# Rigid-body engine accuracy study (overlap volume, yes/no collision); lengths in um.
engine:
  accuracy:
    n_cells: 20
    spacings_um: [0.6, 0.5, 0.4, 0.3, 0.2]
    default_spacing_um: 0.4
    n_poses: 12
    reference_line_um: 0.01
    target_overlap_um3: 60.0
    gaps_um: [-0.4, -0.2, -0.1, 0.05, 0.1, 0.2, 0.4, 0.8, 1.2, 2.0, 3.0]
    repeats: 20

# Drag and agitation of segmented branches (Figure 2c-e, S1); lengths in um.
confinement:
  cell_length_um: 12.8
  body_spacing_um: 0.4
  drag_directions: 1000
  drag_step_cell_lengths: 0.03
  drag_max_cell_lengths: 1.3
  contact_threshold_um3: 1.0
  agitation_steps: 3000
  agitation_replicates: 100
  translation_um: 0.4
  rotation_deg: 2.0
  fit_fraction: 0.1
  caged_replicates: 50
  rejection_volume_um3: 0.01
  figure_branch_cells: 20

# Microscope images (Figures 2a, 5, S5): synthetic with known truth unless a key names your own
# files (images.*.fields, groups.table, scars.stacks, cells.crops); lengths in um.
images:
  split_jobs: true
  colour:
    fields: {}
    channel_order: [transmission, green, red]
    pixel_um: 0.0
    max_saturated: 0.01
    n_fraction: 1.0
    default_n: 300
    rare_n_e: 0.05
    synthetic_pixel_um: 1.0
    field_px: 1024
    coverage: 0.12
    segment:
      smooth_um: 0.5
      threshold: null
      elevation: distance
      core_scale: 0.25
      watershed_footprint: 0.3
      watershed_depth: 0.35
      min_region_fraction: 0.0
      absorb_um: 0.0
      absorb_fraction: 0.05
      min_peak_um: 4.0
      min_diameter_um: 6.0
      drop_border: true
      flat_field_block_px: 32
      background_k: 5.0
      near_um: 10.0
    classes:
      fraction_threshold: 0.15
      min_colour_overlap: 0.25
      channel_threshold_scale: 1.0
      background_k: 6.0
      background_margin_px: 5
    sweep_thresholds: [0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5]
    examples: 3
    examples_condition: "50 rpm"
  groups:
    fields: {}
    channel_order: [transmission]
    pixel_um: 0.0
    max_saturated: 0.01
    table: ''
    group_column: group
    size_column: area
    size_kind: area
    units: um
    table_pixel_um: 0.0
    synthetic_pixel_um: 2.0
    field_px: 2048
    coverage: 0.3
    touching_share: 0.06
    overlap_share: 0.02
    segment:
      smooth_um: 0.5
      threshold: null
      elevation: darkness
      core_scale: 0.25
      watershed_footprint: 0.3
      watershed_depth: 0.1
      min_region_fraction: 0.0
      absorb_um: 4.0
      absorb_fraction: 0.05
      min_peak_um: 4.0
      min_diameter_um: 10.0
      drop_border: true
      flat_field_block_px: 32
      background_k: 5.0
      near_um: 10.0
  sizes:
    n_fraction: 1.0
    ace2_mean_um: 30.0
    ace2_sd_um: 8.0
    rsr1_mean_um: 22.0
    rsr1_sd_um: 6.0
  vortex:
    n_groups: 300
    mean_um: 300.0
    sd_um: 120.0
    medium_break: 0.0005
    strong_break: 0.0002
    caged_min_cells: 10
  scars:
    stacks: {}
    voxel_um: []
    synthetic_voxel_um: [0.25, 0.1, 0.1]
    measure:
      smooth_um: 0.1
      scar_over_wall: 3.0
      min_scar_um3: 0.02
      max_fit_points: 6000
  cells:
    crops: {}
    pixel_um: 0.0
    synthetic_pixel_um: 0.16
  accuracy:
    colour_pixel_um: [0.5, 1.0, 2.0]
    group_pixel_um: [1.0, 2.0, 4.0]
    footprints: [0.0, 0.15, 0.3, 0.5, 0.8]
    z_steps_um: [0.15, 0.25, 0.4]
    field_um: 512.0
    group_field_um: 2048.0
    n_groups: 60
    n_cells: 6

# Protocol and input studies (issue 18): readings of the push-and-jiggle protocol (simulation
# units) and the SEM stand-in's sensitivity (um); units and meaning in config/README.md.
sensitivity:
  trees:
    readings: [today, hard, backoff, step2, threshold, cold, points, alpha1, alpha16]
    n_pairs: 20
    n_pairs_100: 10
    n_control: 10
    block_size: 10
    kicks_per_cycle: [25, 100]
    cycles: 25
  sem:
    voxel_um: 0.5
    stack_side_um: 64.0
    block_sides_um: [16.0, 24.0, 32.0, 40.0, 48.0, 64.0]
    positions: 4
    knob_packings: [0.30, 0.38, 0.45]
    knob_branch_cells: [10.0, 20.0, 40.0]
    knob_side_um: 40.0
    quality_stacks: 2
    drag_directions: 200
    caging_cells: [10.0, 30.0]
    caging_steps: 1000
    caging_replicates: 20
