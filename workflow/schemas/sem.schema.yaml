$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  SEM pipeline of Figure 2b and 2f: a voxel stack (the default synthetic block, or your own TIFF,
  HDF5 or Zarr stack) -> cells -> mother-daughter bonds -> branches -> meshes, convex hulls, alpha
  shapes -> coordination numbers. Lengths in micrometres (um). To run on your own stack set
  `sem.input` to its path (and `sem.voxel_um` if the file carries no voxel size); its look (walls
  bright, dark or not visible; resin dark or bright) is detected, or set by `sem.appearance` and
  `sem.resin`, and the bond model is then calibrated on synthetic stacks of that look at your
  stack's voxel size. A preflight starts `sem_cells`: it logs the stack's dimensions, dtype,
  dynamic range, foreground share, detected appearance and cell size against
  `sem.cell_volume_um3` (all in the provenance of the outputs), and stops a stack the chain
  cannot handle (2-D, a mask, constant, NaN voxels, no cells against a background, cells under six
  voxels across or far from the configured size) with a message before any output. Target
  `sem_cells` writes the cells alone: `results/sem/labels.zarr` and `results/sem/labels.tif` (cell labels to open in
  napari or Fiji, with the voxel size), the per-cell table `results/sem/cells.csv` (with
  `sem.block_jobs` > 1 it comes with `sem_branches` instead, made from the contact groups' moment
  sums, so the merge job does not scan the label volume again) and `results/sem/cell_slices.png` (orthogonal slices with the label outlines, to check the
  segmentation by eye); target `sem_branches` adds bonds, branches, meshes, hull penetrations and
  coordination numbers (a stack with fewer than two branches of `sem.min_branch_cells` cells gets
  its bonds and branches and an empty coordination table whose provenance says why). The model
  (`results/sem/bond_model.pkl`: boosted trees that say whether a contact is a bond, a logistic
  model for which cell is the mother) is a pickle tied to the installed scikit-learn version; it
  is remade when its inputs change, and loading one made with another version fails with a
  message to delete it. Quality against ground truth (`results/sem/quality.csv`) is scored over
  the cells a segmentation can recover: true cells with at least `sem.min_cell_volume_um3` in the
  block (slivers cut by the block faces are left out, as for AP@0.5). A bond counts as visible
  when its two cells share a voxel face in the block; the true branches are the components of the
  visible intact bonds between those cells.
type: object
additionalProperties: false
properties:
  input:
    type: string
    default: synthetic
    description: >
      the stack to analyse: "synthetic" (the default generated stack) or the path of your stack,
      relative to the working directory, ending .tif/.tiff, .h5/.hdf5/.hdf or .zarr (another suffix
      is refused before any job)
  dataset:
    type: string
    default: ""
    description: >
      HDF5 dataset path or Zarr array inside a group ("" = the file's only dataset); not for a TIFF
  voxel_um:
    type: array
    items: {type: number, exclusiveMinimum: 0.005, maximum: 5}
    minItems: 0
    maxItems: 3
    default: []
    description: >
      voxel size of a user stack (um; z, y, x; 0, 1 or 3 values: [] = from the file's metadata, one
      value for isotropic voxels); must agree with the metadata within 1 % when both exist
  appearance:
    type: string
    enum: [auto, bright_walls, dark_walls, filled]
    default: auto
    description: >
      what the input's cells look like: bright_walls (walls brighter than the cytoplasm, SBF-SEM
      backscatter as recorded), dark_walls (walls or membranes darker than the cytoplasm, heavy-
      metal stain shown inverted), filled (cells of one grey level, no visible walls, e.g.
      fluorescence), or auto (detected; logged and in the provenance of every SEM output). The
      calibration stacks are drawn in the look used
  resin:
    type: string
    enum: [auto, dark, bright]
    default: auto
    description: the background's polarity, darker or brighter than the cells (auto = detected)
  cell_volume_um3:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e+6
    default: 110.0
    description: >
      typical cell volume (um^3) the preflight compares the stack's cells with: cells more than
      5 times larger or smaller in half-width stop the run (a wrong voxel_um), more than 2 times
      give a warning
  side_um:
    type: number
    minimum: 8
    maximum: 1000
    default: 64.0
    description: side of the default synthetic block (um)
  synthetic_voxel_um:
    type: number
    minimum: 0.05
    maximum: 2
    default: 0.25
    description: isotropic voxel size of the synthetic stacks (um); must be one of accuracy_voxel_um
  synthetic_appearance:
    type: string
    enum: [bright_walls, dark_walls, filled]
    default: bright_walls
    description: >
      look of the synthetic stack and of the quality stacks (and of the calibration stacks for
      the synthetic input): bright_walls, dark_walls or filled (see appearance)
  synthetic_resin:
    type: string
    enum: [dark, bright]
    default: dark
    description: resin polarity of the synthetic stack and the quality stacks
  artefacts:
    type: object
    default: {}
    additionalProperties: false
    description: >
      SBF-SEM artefacts drawn on the synthetic stack and the quality stacks (all off by default;
      the calibration stacks never have them)
    properties:
      slice_gain_sd:
        type: number
        minimum: 0
        maximum: 1
        default: 0.0
        description: >
          sd of an independent log-gain per z-slice (uneven brightness between slices;
          dimensionless)
      slice_offset_sd:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.0
        description: >
          sd of an independent additive offset per z-slice (intensity, on the 0-1 scale of the
          grey levels)
      lateral_drift_um:
        type: number
        minimum: 0
        maximum: 5
        default: 0.0
        description: >
          sd of the lateral (y, x) step between successive slices, a random walk (um per slice;
          the chain does not register slices: register a drifting stack before the run)
      streaks_per_slice:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: >
          mean number (Poisson) of charging streaks per slice, each one row decaying along x
          (count)
      streak_amplitude:
        type: number
        minimum: 0
        maximum: 1
        default: 0.3
        description: brightness a charging streak starts with (0-1 scale of the grey levels)
      streak_length_um:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 4.0
        description: decay length of a charging streak along x (um)
      knife_marks:
        type: integer
        minimum: 0
        maximum: 1000
        default: 0
        description: stripes along y at random x, the same in every slice (count)
      knife_mark_amplitude:
        type: number
        minimum: 0
        maximum: 1
        default: 0.1
        description: brightness of a knife mark, random sign (0-1 scale of the grey levels)
      knife_mark_um:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.3
        description: width (FWHM) of a knife mark (um)
  packing:
    type: number
    minimum: 0.01
    maximum: 0.6
    default: 0.38
    description: target packing fraction of the grown cells (dimensionless; the paper's block 0.38)
  branch_cells:
    type: number
    minimum: 1
    maximum: 10000
    default: 20.0
    description: mean branch size when bonds break (cells)
  cells_per_cluster:
    type: number
    minimum: 1
    maximum: 100000
    default: 150.0
    description: cells per grown cluster, which sets the number of founders (cells)
  calibration_stacks:
    type: integer
    minimum: 1
    maximum: 100
    default: 4
    description: >
      synthetic stacks (seeds apart from the evaluated ones) the bond model (boosted trees for bond
      or not, logistic for direction) is fitted on (count)
  calibration_side_um:
    type: number
    minimum: 8
    maximum: 1000
    default: 48.0
    description: side of every calibration and quality stack (um)
  quality_stacks:
    type: integer
    minimum: 1
    maximum: 100
    default: 10
    description: synthetic stacks the chain is scored on against their ground truth (count)
  accuracy_voxel_um:
    type: array
    items: {type: number, minimum: 0.05, maximum: 2}
    minItems: 1
    default: [0.25, 0.5, 0.75]
    description: >
      voxel sizes of the `segmentation` accuracy panel (um; distinct, including synthetic_voxel_um)
  accuracy_side_um:
    type: number
    minimum: 8
    maximum: 1000
    default: 40.0
    description: side of the stacks of the accuracy panels (um)
  accuracy_appearances:
    type: array
    items:
      type: string
      enum: [bright_walls on dark resin, bright_walls on bright resin, dark_walls on bright resin, dark_walls on dark resin, filled on dark resin, filled on bright resin]
    minItems: 0
    default: [bright_walls on dark resin, bright_walls on bright resin, dark_walls on bright resin, dark_walls on dark resin, filled on dark resin, filled on bright resin]
    description: >
      looks of the `SEM looks` accuracy panels (distinct; [] = none): each is drawn clean at
      synthetic_voxel_um, its bond model calibrated on stacks of that look, and the chain (look
      detected) scored for cell AP@0.5, bond precision and recall and branch ARI
  accuracy_artefacts:
    type: object
    default: {}
    additionalProperties: false
    description: >
      artefacts of the `SEM looks` accuracy panels: each of slice_gain_sd, slice_offset_sd,
      lateral_drift_um, streaks_per_slice and knife_marks that is not 0 is drawn alone on the
      synthetic look (then all together), with the strengths below; the bond model is the one of
      the clean look, as for a user stack
    properties:
      slice_gain_sd:
        type: number
        minimum: 0
        maximum: 1
        default: 0.05
        description: >
          sd of an independent log-gain per z-slice (uneven brightness between slices;
          dimensionless)
      slice_offset_sd:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.03
        description: >
          sd of an independent additive offset per z-slice (intensity, on the 0-1 scale of the
          grey levels)
      lateral_drift_um:
        type: number
        minimum: 0
        maximum: 5
        default: 0.05
        description: >
          sd of the lateral (y, x) step between successive slices, a random walk (um per slice;
          the chain does not register slices: register a drifting stack before the run)
      streaks_per_slice:
        type: number
        minimum: 0
        maximum: 100
        default: 0.5
        description: >
          mean number (Poisson) of charging streaks per slice, each one row decaying along x
          (count)
      streak_amplitude:
        type: number
        minimum: 0
        maximum: 1
        default: 0.3
        description: brightness a charging streak starts with (0-1 scale of the grey levels)
      streak_length_um:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 4.0
        description: decay length of a charging streak along x (um)
      knife_marks:
        type: integer
        minimum: 0
        maximum: 1000
        default: 4
        description: stripes along y at random x, the same in every slice (count)
      knife_mark_amplitude:
        type: number
        minimum: 0
        maximum: 1
        default: 0.1
        description: brightness of a knife mark, random sign (0-1 scale of the grey levels)
      knife_mark_um:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.3
        description: width (FWHM) of a knife mark (um)
  smooth_um:
    type: number
    minimum: 0
    maximum: 5
    default: 0.2
    description: Gaussian smoothing before the thresholds (um); textured filled cells are labelled at no less than two voxels
  marker_depth_um:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.8
    description: depth inside the cytoplasm where a watershed marker starts (um)
  min_cell_volume_um3:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 5000
    default: 8.0
    description: smallest segment kept as a cell (um^3; below the 5000 um^3 largest median cell)
  max_foreground:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.9
    description: >
      a stack with a larger foreground share is rejected (fraction; a mask, inverted contrast, no
      resin)
  neck_ratio:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.85
    description: >
      cells without bright walls (filled; walls as dark as the resin) are split where the
      foreground's depth at the neck between two centres is below this share of the shallower
      centre's depth (dimensionless; lower = fewer splits)
  wall_um:
    type: number
    minimum: 0
    maximum: 2
    default: 0.25
    description: >
      wall thickness cells are grown by when their walls are as dark as the resin (dark walls on
      dark resin, bright walls on bright resin) and so are segmented inside them (um)
  slice_gains:
    type: string
    enum: [auto, median, none]
    default: auto
    description: >
      slice-to-slice brightness correction: median (every z-slice scaled to the median of all
      slice medians, for SBF-SEM drift), none (slices left as they are, e.g. confocal stacks
      whose slice median is a background that does not drift), auto (median, but none for a
      stack taken as filled)
  reach_um:
    type: number
    exclusiveMinimum: 0
    maximum: 5
    default: 0.75
    description: cells grow by this much before contacts are taken, so fracture gaps are bridged (um)
  remesh_um:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 1.0
    description: grid of the remeshed branch surfaces (um; larger = fewer vertices)
  alpha_um:
    type: number
    exclusiveMinimum: 0
    maximum: 1000
    default: 3.0
    description: alpha radius of the branch alpha shapes (um)
  penetration_tol_um:
    type: number
    minimum: 0
    maximum: 10
    default: 0.25
    description: depth inside another branch's convex hull that counts as penetrating (um)
  min_branch_cells:
    type: integer
    minimum: 1
    maximum: 10000
    default: 5
    description: smallest branch given geometry and a coordination number (cells)
  max_in_memory_voxels:
    type: number
    minimum: 0
    maximum: 1.0e+13
    default: 2.7e+8
    description: >
      stacks with more voxels (voxels; 2.7e8 is about 640^3; 0 = every stack) run the chain
      blockwise (cells, contacts, shapes, branch crops) over the Zarr label volume, with peak
      memory set by the blocks (sem.block_voxels), not the stack
  block_jobs:
    type: integer
    minimum: 1
    maximum: 100000
    default: 1
    description: >
      jobs per fanned-out stage of the blockwise chain (count). 1: sem_cells and sem_branches run
      the chain alone. More: the stack is always taken blockwise and every heavy stage (cells,
      shapes and contacts, branch geometry) runs as that many group jobs (rules sem_cells_group,
      sem_contacts_group, sem_geometry_group, each followed by one merge: sem_cells, sem_bonds,
      sem_branches), in parallel on local cores or as Slurm jobs; the results are bit-identical
      for any number of jobs and threads (tested on small stacks; at 1024^3 one of 56800 bond
      weights once differed in its last bit with the threads of the job that scores the bonds,
      through BLAS; the scores are now plain row sums). Target sem_plan prints the jobs, memory and projected time of
      every stage. Each group job pays its start-up (about 3 to 10 s), so more jobs than cores
      pay off only when a group holds many blocks (at 512^3, 27 blocks: 4 jobs on 2 cores 0.65x
      of one job, 8 jobs 0.77x, benchmarks/results/sem_jobs.md).
  block_voxels:
    type: integer
    minimum: 16
    maximum: 4096
    default: 192
    description: >
      side of the blocks of the blockwise chain (voxels); each is segmented with a 14 um halo, so
      peak memory per job grows with (block_voxels + 2 x halo)^3
  plan_cores:
    type: array
    items:
      type: integer
      minimum: 1
    minItems: 1
    default: [16, 64, 256]
    description: >
      core counts the sem_plan target projects the wall time of the blockwise chain for (cores),
      on the input and on 2048^3 and 4000^3 cubes, from per-block costs measured on one core
