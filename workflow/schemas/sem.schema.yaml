$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  SEM pipeline (Figure 2b, 2f): synthetic or user voxel stacks -> cells -> bonds -> branches ->
  meshes, hulls, alpha shapes -> coordination numbers. Lengths in micrometres (um).
type: object
additionalProperties: false
properties:
  input:
    type: string
    default: synthetic
    description: >
      "synthetic" (the default generated stack) or the path of the user's stack (.tif/.tiff, .h5/.hdf5,
      .zarr), relative to the working directory
  dataset:
    type: string
    default: ""
    description: HDF5 dataset path or Zarr array inside a group ("" = the file's only dataset)
  voxel_um:
    type: array
    items: {type: number, exclusiveMinimum: 0.005, maximum: 5}
    minItems: 0
    maxItems: 3
    default: []
    description: >
      voxel size of a user stack in um (z, y, x; one value for isotropic); [] = from the file metadata.
      Must agree with the metadata within 1 % when both exist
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
    description: isotropic voxel size of the synthetic stacks (um)
  packing:
    type: number
    minimum: 0.01
    maximum: 0.6
    default: 0.38
    description: target packing fraction of the grown cells (dimensionless; paper block 0.38)
  branch_cells:
    type: number
    minimum: 1
    maximum: 10000
    default: 20.0
    description: mean number of cells per branch when bonds break (cells)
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
    description: synthetic stacks (seeds apart from the evaluated ones) the bond model is fitted on (count)
  calibration_side_um:
    type: number
    minimum: 8
    maximum: 1000
    default: 48.0
    description: side of each calibration and quality stack (um)
  quality_stacks:
    type: integer
    minimum: 1
    maximum: 100
    default: 10
    description: synthetic stacks the chain is scored on against ground truth (count)
  accuracy_voxel_um:
    type: array
    items: {type: number, minimum: 0.05, maximum: 2}
    minItems: 1
    default: [0.25, 0.5, 0.75]
    description: voxel sizes of the segmentation accuracy panel (um)
  accuracy_side_um:
    type: number
    minimum: 8
    maximum: 1000
    default: 40.0
    description: side of the stacks of the segmentation accuracy panel (um)
  smooth_um:
    type: number
    minimum: 0
    maximum: 5
    default: 0.2
    description: Gaussian smoothing before thresholds (um)
  marker_depth_um:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.8
    description: depth inside the cytoplasm at which a watershed marker starts (um)
  min_cell_volume_um3:
    type: number
    exclusiveMinimum: 0
    maximum: 10000
    default: 8.0
    description: smallest segment kept as a cell (um^3)
  max_foreground:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.9
    description: largest foreground share accepted before the stack is rejected as a mask (fraction)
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
    description: depth a branch must reach inside another's convex hull to count as penetrating (um)
  min_branch_cells:
    type: integer
    minimum: 1
    maximum: 10000
    default: 5
    description: smallest branch (cells) given geometry and a coordination number
  figure_branch_cells:
    type: number
    minimum: 1
    maximum: 10000
    default: 20
    description: Figure 2b-e use the mutually entangled branches closest to this size (cells; the paper's had about 20)
  max_in_memory_voxels:
    type: number
    minimum: 0
    maximum: 1.0e+13
    default: 2.7e+8
    description: stacks with more voxels than this (voxels; 0 = always) run the chain blockwise over a Zarr label volume (peak memory set by the block, not the stack)
