$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  The radial mean-field model (equation 1; Figure 4a, 4b; accuracy panel; paper rows).
  Dimensionless: lengths in units of the cluster-barrier distance, times in time_units (1/K for
  K = 1), densities as volume fractions. Geometry: the cluster grows from a compact ball at r = 0;
  a Figure 4b barrier is the immobile spherical shell |r - barrier_centre| <= w/2 of uniform
  density sigma0 (it enters every sum of equation 1 but does not evolve). Scenario "push"
  translates a second grown cluster towards the first along the line through both centres, which
  is exact for profiles that decrease away from their centre (the 3D maximum of the sum then lies
  on that line). Traversal time: first time the cluster density at barrier_centre + w/2 +
  probe_offset reaches threshold_fraction * phi_s; Figure 4b plots it divided by
  t_max_time_units. The gray region of Figure 4b is sigma0 above phi_max - max(grown cluster), the
  densest square barrier that can be pushed through the grown cluster. config/smoke.yaml shrinks
  grids, scans and integration times.
type: object
additionalProperties: false
properties:
  growth_rate:
    type: number
    exclusiveMinimum: 0
    maximum: 1000000.0
    default: 1.0
    description: K, rate of solidification in equation 1 (1/time_units)
  diffusivity:
    type: number
    exclusiveMinimum: 0
    maximum: 1000.0
    default: 0.01
    description: D0, expansion (diffusion-like) constant at zero density (length^2/time_units)
  phi_s:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.3
    description: 'density reached by solidification (paper: 0.3) (volume fraction)'
  phi_max:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.5
    description: 'maximum packing density, where D vanishes (paper: 0.5); must be >= phi_s (volume fraction)'
  radius:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    default: 2.5
    description: outer radius of the tunnelling domain (no flux there); lengths are in units of the cluster-barrier distance (length)
  n_cells:
    type: integer
    minimum: 10
    maximum: 1000000
    default: 2000
    description: 'finite-volume cells on [0, radius] for Figure 4a bottom and 4b; even, for the h-extrapolation (with the default scheme 2000 cells and dt = 0.08 converge the Figure 4b grid to 4e-4, see the accuracy target) (cells)'
  dt_time_units:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.08
    description: nominal time step of the traversal runs (halved when a step would break phi_max) (time_units)
  growth_dt_time_units:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.01
    description: time step for growing the clusters and barriers of Figure 4a and the push scenario, whose stop at centre_fraction phi_s needs steps finer than the traversal runs' (time_units)
  start_ramp_time_units:
    type: number
    minimum: 0
    maximum: 100
    default: 1.0
    description: graded start of the traversal runs, steps grow like dt sqrt(t / ramp) up to dt, which removes the order reduction from the discontinuous seed that dt extrapolation needs (0 = off) (time_units)
  implicit_diffusivity:
    type: boolean
    default: true
    description: evaluate D(r) at the end of each step (solve, update D, solve again; 1.8x per step), which keeps the steps from halving next to phi_max where sigma0 >= 0.49 (true/false)
  seed_radius:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.05
    description: radius of the compact cluster seed at r = 0 (length)
  seed_density:
    type: number
    exclusiveMinimum: 0
    maximum: 0.3
    default: 0.01
    description: uniform density of the cluster seed (volume fraction)
  barrier_centre:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    default: 1.0
    description: 'radius of the barrier shell''s centre (paper: distance 1 from the cluster seed) (length)'
  probe_offset:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.05
    description: traversal is detected at barrier_centre + w/2 + probe_offset, just beyond the far face (length)
  threshold_fraction:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.1
    description: traversal when the cluster density at the probe reaches threshold_fraction * phi_s (of phi_s)
  t_max_time_units:
    type: number
    exclusiveMinimum: 0
    maximum: 1000000.0
    default: 200.0
    description: total integration time of Figure 4b; traversal times are normalised by it (time_units)
  min_cells_per_decay_length:
    type: number
    exclusiveMinimum: 0
    maximum: 1000
    default: 4.0
    description: fewer cells per barrier decay length (or fewer than 2 across the barrier) flags the barrier as unresolved and warns (cells)
  extrapolate_dt:
    type: boolean
    default: true
    description: Richardson-extrapolate traversal times to dt -> 0 over dt_levels runs at dt, 2 dt, ... (the scheme is first order in dt; the accuracy target shows the gain) (true/false)
  dt_levels:
    type: integer
    minimum: 1
    maximum: 4
    default: 3
    description: runs of the dt extrapolation (2 is 2 t(dt) - t(2 dt) at 1.5x the cost; 3 is third order at 1.75x) (runs)
  extrapolate_h:
    type: boolean
    default: true
    description: also run on n_cells / 2 cells and remove the h^2 term, t = (4 t(h) - t(2 h)) / 3 (1.5x the cost) (true/false)
  coarsen_per_case:
    type: boolean
    default: true
    description: run each traversal case (sigma0, w) on the coarsest grid that resolves it, n_cells being the finest (at least min_cells_per_decay_length cells per decay length of the barrier and per front width sqrt(D0/K), two cells across the barrier, barrier faces on cell faces); false runs every case on n_cells (true/false)
  barrier_densities:
    type: array
    minItems: 1
    items:
      type: number
      minimum: 0
      maximum: 1
    default: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.47, 0.49, 0.495, 0.499]
    description: sigma0 values of the Figure 4b square barriers (each <= phi_max) (volume fraction)
  barrier_widths:
    type: array
    minItems: 1
    items:
      type: number
      minimum: 0
      maximum: 10
    default: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    description: widths w of the Figure 4b barriers (one curve each) (length)
  centre_fraction:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.99
    description: the push scenario's clusters are grown until their centre density reaches centre_fraction * phi_s (logistic growth never reaches phi_s itself) (of phi_s)
  push_radius:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    default: 5.0
    description: domain radius for growing the push scenario's cluster (it must hold the whole grown cluster) (length)
  push_n_cells:
    type: integer
    minimum: 10
    maximum: 1000000
    default: 2500
    description: cells on [0, push_radius] (cells)
  push_positions:
    type: integer
    minimum: 2
    maximum: 100
    default: 5
    description: barrier positions drawn in Figure 4a top, from twice the closest approach to the closest approach (positions)
  fig4a_barrier_seed_radius:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.15
    description: half width of the seed shell of the grown barrier of Figure 4a bottom (length)
  fig4a_barrier_seed_density:
    type: number
    exclusiveMinimum: 0
    maximum: 0.3
    default: 0.25
    description: density of that seed shell (volume fraction)
  fig4a_barrier_centre_fraction:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.9
    description: the Figure 4a barrier is grown until its centre reaches this fraction of phi_s, then frozen (with D0 = 0.01 a barrier grown to 0.99 phi_s would have spread over the whole domain) (of phi_s)
  fig4a_t_max_time_units:
    type: number
    exclusiveMinimum: 0
    maximum: 1000000.0
    default: 40.0
    description: integration time of Figure 4a bottom (time_units)
  fig4a_snapshots:
    type: integer
    minimum: 2
    maximum: 100
    default: 9
    description: profiles drawn in Figure 4a (growth in the top panel, tunnelling in the bottom one) (snapshots)
  divergence_densities:
    type: array
    minItems: 1
    items:
      type: number
      minimum: 0
      maximum: 1
    default: [0.45, 0.47, 0.49, 0.495, 0.499, 0.4995, 0.4999]
    description: sigma0 values of the long, fine scan that tests divergence as sigma0 -> phi_max (paper rows); the three largest give the exponent (volume fraction)
  divergence_widths:
    type: array
    minItems: 1
    items:
      type: number
      minimum: 0
      maximum: 10
    default: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    description: widths of the scan that tests 'no divergence with width' (at accuracy_density) (length)
  divergence_width:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.3
    description: barrier width of the density scan (length)
  divergence_n_cells:
    type: integer
    minimum: 10
    maximum: 1000000
    default: 10000
    description: cells of both long scans (resolves sigma0 = 0.4999 with 7 cells per decay length) (cells)
  divergence_t_max_time_units:
    type: number
    exclusiveMinimum: 0
    maximum: 10000000.0
    default: 1000.0
    description: integration time of both long scans (time_units)
  accuracy_density:
    type: number
    minimum: 0
    maximum: 1
    default: 0.49
    description: sigma0 of the representative barrier of the accuracy study (and of the width scan) (volume fraction)
  accuracy_width:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 0.3
    description: width of the representative barrier of the accuracy study (length)
  accuracy_n_cells:
    type: array
    minItems: 1
    items:
      type: integer
      minimum: 10
      maximum: 1000000
    default: [250, 500, 1000, 2000, 4000]
    description: grid sizes of the accuracy study (n_cells is added and marked as the default) (cells)
  accuracy_dt_time_units:
    type: array
    minItems: 1
    items:
      type: number
      exclusiveMinimum: 0
      maximum: 10
    default: [0.32, 0.16, 0.08, 0.04, 0.02]
    description: time steps of the accuracy study (dt_time_units is added and marked as the default) (time_units)
  accuracy_reference_n_cells:
    type: integer
    minimum: 10
    maximum: 1000000
    default: 8000
    description: reference grid of the accuracy study (>= n_cells and every accuracy_n_cells) (cells)
