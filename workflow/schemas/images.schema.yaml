$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Microscope images (Figures 2a, 5, S5): two-colour cluster fields counted red, green and entangled
  (5a, 5b), brightfield group sizes of four strains (5c, 5d) and of two vortexed tubes (2a), bud-scar
  angles from calcofluor z-stacks and single-cell sizes (S5). The inputs are synthetic with known
  truth unless a key names your own data: TIFF / OME-TIFF fields per condition (images.colour.fields),
  brightfield fields per strain or tube (images.groups.fields) or a CSV of measured group areas,
  radii or diameters, one row per group (images.groups.table), z-stacks (images.scars.stacks) and
  single-cell crops (images.cells.crops) per strain; each maps a name to a folder, a glob or a list
  of them, relative to the working directory. Every file is read and checked (dimensions, channels,
  blank or saturated, pixel size, unknown groups) by the first images job, and a bad one stops the
  workflow with a message naming it before any image measurement is written; CSV rows lacking a
  group or a size are listed in results/images/missing_rows.csv (and per strain or tube), not
  dropped silently.
  Lengths in micrometres (um), angles in degrees.
type: object
additionalProperties: false
properties:
  split_jobs:
    type: boolean
    default: true
    description: >-
      one job per condition, strain or tube (true: parallel at the paper's sizes) or one job per
      study (false: fewer job start-ups at toy sizes); the numbers do not depend on it
  colour:
    type: object
    default: {}
    additionalProperties: false
    description: Figure 5a, 5b, two-colour fields (transmission, green, red)
    properties:
      fields:
        type: object
        default: {}
        propertyNames: {enum: ['50 rpm', '150 rpm', '250 rpm', 'saline small', 'saline large', 'control']}
        additionalProperties:
          anyOf:
            - {type: string, minLength: 1}
            - {type: array, items: {type: string, minLength: 1}, minItems: 1}
        description: >-
          your two-colour fields per condition: condition -> folder, glob or list of TIFF / OME-TIFF
          files, each holding the channels of channel_order ({} = the synthetic fields with the paper's
          conditions); conditions you leave out are not drawn
      channel_order:
        type: array
        items: {type: string, minLength: 1}
        minItems: 3
        uniqueItems: true
        default: [transmission, green, red]
        description: >-
          names of your files' channels in file order; must include transmission, green and red (other
          names are read and ignored)
      pixel_um:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: >-
          pixel size of your fields (um; 0 = from the files' OME or ImageJ metadata, which must agree
          within 1 % when both are given)
      max_saturated:
        type: number
        minimum: 0
        maximum: 1
        default: 0.01
        description: >-
          a channel with a larger share of pixels at the integer type's maximum is refused as saturated
          (fraction)
      n_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0
        description: >-
          synthetic: the share of the paper's N counted per condition (fraction; the smoke config shrinks
          it)
      default_n:
        type: integer
        minimum: 10
        maximum: 100000
        default: 300
        description: >-
          synthetic N of the conditions for which the paper gives none (250 rpm, saline, control;
          clusters)
      rare_n_e:
        type: number
        minimum: 0
        maximum: 1
        default: 0.05
        description: >-
          synthetic n_e at 250 rpm, where the paper says 'rare' (dimensionless)
      synthetic_pixel_um:
        type: number
        minimum: 0.05
        maximum: 20
        default: 1.0
        description: >-
          pixel size of the synthetic confocal fields (um; one of accuracy.colour_pixel_um)
      field_px:
        type: integer
        minimum: 128
        maximum: 8192
        default: 1024
        description: >-
          side of a synthetic field (pixels)
      coverage:
        type: number
        minimum: 0.01
        maximum: 0.4
        default: 0.12
        description: >-
          area share of a synthetic field the clusters' discs cover (fraction)
      segment:
        type: object
        default: {}
        additionalProperties: false
        description: >-
          segmentation of the transmission channel (the Methods' threshold, hole filling,
          watershed, size filter and dropping of border objects)
        properties:
          smooth_um:
            type: number
            minimum: 0
            maximum: 20
            default: 0.5
            description: >-
              Gaussian sigma of the darkness before the threshold (um)
          threshold:
            type: [number, "null"]
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: null
            description: >-
              darkness threshold 1 - I / I_background (dimensionless; null = Otsu's over the pixels near
              objects)
          elevation:
            type: string
            enum: [darkness, distance]
            default: distance
            description: >-
              what the watershed splitting touching clusters runs on: 'darkness' (each cluster's dark core,
              smoothed at core_scale x its radius) or 'distance' (distance to the background)
          core_scale:
            type: number
            exclusiveMinimum: 0
            maximum: 2
            default: 0.25
            description: >-
              smoothing sigma of the darkness elevation as a fraction of each component's equivalent radius
              (dimensionless)
          watershed_footprint:
            type: number
            minimum: 0
            maximum: 2
            default: 0.3
            description: >-
              minimum distance between watershed markers as a fraction of the component's equivalent radius
              (dimensionless; 0 = no watershed)
          watershed_depth:
            type: number
            minimum: 0
            exclusiveMaximum: 1
            default: 0.35
            description: >-
              how far a marker must rise above the saddle to a higher one, as a fraction of the component's
              highest elevation (dimensionless; 0 = no condition)
          min_region_fraction:
            type: number
            minimum: 0
            exclusiveMaximum: 1
            default: 0.0
            description: >-
              a marker whose watershed region is smaller than this fraction of the component's largest region
              is dropped (dimensionless; 0 = keep all)
          absorb_um:
            type: number
            minimum: 0
            maximum: 50
            default: 0.0
            description: >-
              an object within this distance of one more than 1 / absorb_fraction times its area is
              merged into it, as a piece cut off at the threshold (um; 0 = never)
          absorb_fraction:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.05
            description: >-
              largest area ratio of a merged piece to its neighbour (dimensionless)
          min_peak_um:
            type: number
            minimum: 0
            maximum: 100
            default: 4.0
            description: >-
              a marker's minimum distance to the background (um)
          min_diameter_um:
            type: number
            minimum: 0
            maximum: 1000
            default: 6.0
            description: >-
              objects with a smaller equivalent diameter 2 sqrt(A / pi) are dropped (um)
          drop_border:
            type: boolean
            default: true
            description: >-
              drop objects touching the field's edge
          flat_field_block_px:
            type: integer
            minimum: 4
            maximum: 1024
            default: 32
            description: >-
              block size of the illumination fit (pixels)
          background_k:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 5.0
            description: >-
              objects are first found this many robust sds above the background (dimensionless)
          near_um:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 10.0
            description: >-
              Otsu's threshold is taken over pixels within this distance of those objects (um)
      classes:
        type: object
        default: {}
        additionalProperties: false
        description: >-
          colour classes (the Methods'; the paper tuned its thresholds per experiment, tangle keeps
          one and shows the sweep)
        properties:
          fraction_threshold:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.15
            description: >-
              a cluster is red (green) when more than this share of its pixels is red (green); both when both
              are, unknown when neither (fraction)
          min_colour_overlap:
            type: number
            minimum: 0
            exclusiveMaximum: 1
            default: 0.25
            description: >-
              a 'both' cluster whose red and green pixels overlap less than this (|red & green| / min(|red|,
              |green|)) is a red and a green cluster side by side (the Methods' visual check of entangled
              clusters; fraction; 0 = no check)
          channel_threshold_scale:
            type: number
            minimum: 0.1
            maximum: 10
            default: 1.0
            description: >-
              factor on each channel's binarisation threshold (max of Otsu inside clusters and the background
              + background_k sds; dimensionless)
          background_k:
            type: number
            minimum: 0
            maximum: 100
            default: 6.0
            description: >-
              robust sds above the background a fluorescent pixel must be (dimensionless)
          background_margin_px:
            type: integer
            minimum: 0
            maximum: 1000
            default: 5
            description: >-
              the background of the channel thresholds excludes this margin around clusters (pixels)
      sweep_thresholds:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        minItems: 1
        default: [0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5]
        description: >-
          pixel-fraction thresholds of the sweep of n_e against its truth (fractions; the default is
          added)
      examples:
        type: integer
        minimum: 1
        maximum: 20
        default: 3
        description: >-
          example clusters of Figure 5a (count)
      examples_condition:
        type: string
        enum: ['50 rpm', '150 rpm', '250 rpm', 'saline small', 'saline large', 'control']
        default: 50 rpm
        description: >-
          the condition Figure 5a's examples come from
  groups:
    type: object
    default: {}
    additionalProperties: false
    description: brightfield group fields of Figures 2a, 5c, 5d (Zeiss Axio Zoom), or your CSV of sizes
    properties:
      fields:
        type: object
        default: {}
        propertyNames: {enum: ['ace2', 'ace2 mac', 'ace2 rsr1', 'ace2 rsr1 mac', 'medium', 'medium + strong']}
        additionalProperties:
          anyOf:
            - {type: string, minLength: 1}
            - {type: array, items: {type: string, minLength: 1}, minItems: 1}
        description: >-
          your brightfield fields per strain (Figure 5c, 5d) or tube (Figure 2a): name -> folder, glob or
          list of TIFF / OME-TIFF files ({} with table '' = synthetic)
      channel_order:
        type: array
        items: {type: string, minLength: 1}
        minItems: 1
        uniqueItems: true
        default: [transmission]
        description: >-
          names of your brightfield files' channels in file order; must include transmission
      pixel_um:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: >-
          pixel size of your brightfield fields (um; 0 = from the files' metadata)
      max_saturated:
        type: number
        minimum: 0
        maximum: 1
        default: 0.01
        description: >-
          largest share of saturated pixels accepted (fraction)
      table:
        type: string
        default: ""
        description: >-
          your CSV of already measured groups, one row per group, e.g. exported from Fiji ('' = none);
          group names must be those of groups.fields; not with groups.fields
      group_column:
        type: string
        minLength: 1
        default: group
        description: >-
          the CSV column naming each row's strain or tube
      size_column:
        type: string
        minLength: 1
        default: area
        description: >-
          the CSV column holding the size
      size_kind:
        type: string
        enum: [area, radius, diameter]
        default: area
        description: >-
          what the size column holds (a diameter is taken as the equivalent diameter 2 sqrt(A / pi))
      units:
        type: string
        enum: [um, mm, nm, px]
        default: um
        description: >-
          length unit of the size column (areas in its square; px needs table_pixel_um)
      table_pixel_um:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: >-
          um per pixel when units is px (um)
      synthetic_pixel_um:
        type: number
        minimum: 0.1
        maximum: 50
        default: 2.0
        description: >-
          pixel size of the synthetic brightfield fields (um; one of accuracy.group_pixel_um)
      field_px:
        type: integer
        minimum: 128
        maximum: 8192
        default: 2048
        description: >-
          side of a synthetic brightfield field (pixels)
      coverage:
        type: number
        minimum: 0.01
        maximum: 0.4
        default: 0.3
        description: >-
          area share of a synthetic field the groups' discs cover (fraction)
      touching_share:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.06
        description: >-
          synthetic: share of groups laid touching a neighbour (fraction)
      overlap_share:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.02
        description: >-
          synthetic: share of groups laid overlapping a neighbour (fraction)
      segment:
        type: object
        default: {}
        additionalProperties: false
        description: >-
          segmentation of the brightfield groups (the Methods' threshold, hole filling,
          watershed, size filter and dropping of border objects)
        properties:
          smooth_um:
            type: number
            minimum: 0
            maximum: 20
            default: 0.5
            description: >-
              Gaussian sigma of the darkness before the threshold (um)
          threshold:
            type: [number, "null"]
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: null
            description: >-
              darkness threshold 1 - I / I_background (dimensionless; null = Otsu's over the pixels near
              objects)
          elevation:
            type: string
            enum: [darkness, distance]
            default: darkness
            description: >-
              what the watershed splitting touching clusters runs on: 'darkness' (each cluster's dark core,
              smoothed at core_scale x its radius) or 'distance' (distance to the background)
          core_scale:
            type: number
            exclusiveMinimum: 0
            maximum: 2
            default: 0.25
            description: >-
              smoothing sigma of the darkness elevation as a fraction of each component's equivalent radius
              (dimensionless)
          watershed_footprint:
            type: number
            minimum: 0
            maximum: 2
            default: 0.3
            description: >-
              minimum distance between watershed markers as a fraction of the component's equivalent radius
              (dimensionless; 0 = no watershed)
          watershed_depth:
            type: number
            minimum: 0
            exclusiveMaximum: 1
            default: 0.1
            description: >-
              how far a marker must rise above the saddle to a higher one, as a fraction of the component's
              highest elevation (dimensionless; 0 = no condition)
          min_region_fraction:
            type: number
            minimum: 0
            exclusiveMaximum: 1
            default: 0.0
            description: >-
              a marker whose watershed region is smaller than this fraction of the component's largest region
              is dropped (dimensionless; 0 = keep all)
          absorb_um:
            type: number
            minimum: 0
            maximum: 50
            default: 4.0
            description: >-
              an object within this distance of one more than 1 / absorb_fraction times its area is
              merged into it, as a piece cut off at the threshold (um; 0 = never)
          absorb_fraction:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: 0.05
            description: >-
              largest area ratio of a merged piece to its neighbour (dimensionless)
          min_peak_um:
            type: number
            minimum: 0
            maximum: 100
            default: 4.0
            description: >-
              a marker's minimum distance to the background (um)
          min_diameter_um:
            type: number
            minimum: 0
            maximum: 1000
            default: 10.0
            description: >-
              objects with a smaller equivalent diameter 2 sqrt(A / pi) are dropped (um)
          drop_border:
            type: boolean
            default: true
            description: >-
              drop objects touching the field's edge
          flat_field_block_px:
            type: integer
            minimum: 4
            maximum: 1024
            default: 32
            description: >-
              block size of the illumination fit (pixels)
          background_k:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 5.0
            description: >-
              objects are first found this many robust sds above the background (dimensionless)
          near_um:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 10.0
            description: >-
              Otsu's threshold is taken over pixels within this distance of those objects (um)
  sizes:
    type: object
    default: {}
    additionalProperties: false
    description: >-
      synthetic Figure 5c, 5d groups, drawn with exactly the paper's factors, t and df (the ancestors'
      sizes are choices; the Methods give none)
    properties:
      n_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0
        description: >-
          share of the paper's groups (df + 2) drawn; below 1, t is scaled by sqrt of it so the effect
          size is the paper's (fraction)
      ace2_mean_um:
        type: number
        minimum: 1
        maximum: 1000
        default: 30.0
        description: >-
          mean diameter of the ace2 groups (um)
      ace2_sd_um:
        type: number
        minimum: 0.1
        maximum: 1000
        default: 8.0
        description: >-
          sd of the ace2 group diameters (um)
      rsr1_mean_um:
        type: number
        minimum: 1
        maximum: 1000
        default: 22.0
        description: >-
          mean diameter of the ace2 rsr1 groups (um)
      rsr1_sd_um:
        type: number
        minimum: 0.1
        maximum: 1000
        default: 6.0
        description: >-
          sd of the ace2 rsr1 group diameters (um)
  vortex:
    type: object
    default: {}
    additionalProperties: false
    description: >-
      synthetic Figure 2a tubes (Methods: both vortexed at medium speed, the second also at strong):
      ace2 mac groups; each vortexing breaks every bond with a probability, and pieces smaller than
      caged_min_cells leave their group (all choices: the paper gives no numbers)
    properties:
      n_groups:
        type: integer
        minimum: 4
        maximum: 100000
        default: 300
        description: >-
          groups per tube before vortexing (count)
      mean_um:
        type: number
        minimum: 1
        maximum: 10000
        default: 300.0
        description: >-
          mean group diameter before vortexing (um)
      sd_um:
        type: number
        minimum: 0.1
        maximum: 10000
        default: 120.0
        description: >-
          sd of the group diameters before vortexing (um)
      medium_break:
        type: number
        minimum: 0
        maximum: 1
        default: 0.0005
        description: >-
          probability that a bond breaks at medium vortexing (fraction)
      strong_break:
        type: number
        minimum: 0
        maximum: 1
        default: 0.0002
        description: >-
          probability that a bond breaks at the extra strong vortexing (fraction)
      caged_min_cells:
        type: integer
        minimum: 1
        maximum: 100000
        default: 10
        description: >-
          a broken-off piece of at least this many cells stays entangled in its group (cells)
  scars:
    type: object
    default: {}
    additionalProperties: false
    description: Figure S5, calcofluor confocal z-stacks of single cells (one cell per stack)
    properties:
      stacks:
        type: object
        default: {}
        propertyNames: {enum: ['ace2', 'ace2 rsr1']}
        additionalProperties:
          anyOf:
            - {type: string, minLength: 1}
            - {type: array, items: {type: string, minLength: 1}, minItems: 1}
        description: >-
          your z-stacks per strain: strain -> folder, glob or list of TIFF stacks (z, y, x) of one cell
          each ({} = synthetic, the paper's 9 and 12 cells)
      voxel_um:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 10}
        minItems: 0
        maxItems: 3
        default: []
        description: >-
          voxel size of your stacks (um; z, y, x; [] = from the files, one value for isotropic voxels)
      synthetic_voxel_um:
        type: array
        items: {type: number, minimum: 0.02, maximum: 1}
        minItems: 3
        maxItems: 3
        default: [0.25, 0.1, 0.1]
        description: >-
          voxel size of the synthetic stacks (um; z, y, x; the z step is one of accuracy.z_steps_um)
      measure:
        type: object
        default: {}
        additionalProperties: false
        description: scar measurement (wall threshold, ellipsoid fit, bright scars, birth scar the largest)
        properties:
          smooth_um:
            type: number
            minimum: 0
            maximum: 1
            default: 0.1
            description: >-
              Gaussian smoothing of the stack (um)
          scar_over_wall:
            type: number
            exclusiveMinimum: 1
            maximum: 100
            default: 3.0
            description: >-
              scars are brighter than this times the wall's median (dimensionless)
          min_scar_um3:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 0.02
            description: >-
              smallest scar volume (um^3)
          max_fit_points:
            type: integer
            minimum: 100
            maximum: 1000000
            default: 6000
            description: >-
              wall points the ellipsoid is fitted to (count)
  cells:
    type: object
    default: {}
    additionalProperties: false
    description: single-cell widefield crops for the cell diameters (Methods; maximum Feret diameter)
    properties:
      crops:
        type: object
        default: {}
        propertyNames: {enum: ['ace2', 'ace2 rsr1']}
        additionalProperties:
          anyOf:
            - {type: string, minLength: 1}
            - {type: array, items: {type: string, minLength: 1}, minItems: 1}
        description: >-
          your single-cell crops per strain: strain -> folder, glob or list of 2-D TIFF files, one cell
          each, dark on a bright background ({} = synthetic, 10 per strain)
      pixel_um:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: >-
          pixel size of your crops (um; 0 = from the files' metadata)
      synthetic_pixel_um:
        type: number
        minimum: 0.02
        maximum: 2
        default: 0.16
        description: >-
          pixel size of the synthetic crops (um; 40x widefield)
  accuracy:
    type: object
    default: {}
    additionalProperties: false
    description: accuracy against cost of the image knobs, on small synthetic inputs with truth
    properties:
      colour_pixel_um:
        type: array
        items: {type: number, minimum: 0.05, maximum: 20}
        minItems: 1
        uniqueItems: true
        default: [0.5, 1.0, 2.0]
        description: >-
          pixel sizes of the two-colour fields (um; include colour.synthetic_pixel_um)
      group_pixel_um:
        type: array
        items: {type: number, minimum: 0.1, maximum: 50}
        minItems: 1
        uniqueItems: true
        default: [1.0, 2.0, 4.0]
        description: >-
          pixel sizes of the brightfield group fields (um; include groups.synthetic_pixel_um)
      footprints:
        type: array
        items: {type: number, minimum: 0, maximum: 2}
        minItems: 1
        uniqueItems: true
        default: [0.0, 0.15, 0.3, 0.5, 0.8]
        description: >-
          watershed footprints of the two-colour segmentation (fractions of the equivalent radius; 0 = no
          watershed)
      z_steps_um:
        type: array
        items: {type: number, minimum: 0.02, maximum: 1}
        minItems: 1
        uniqueItems: true
        default: [0.15, 0.25, 0.4]
        description: >-
          z steps of the calcofluor stacks (um; include scars.synthetic_voxel_um[0])
      field_um:
        type: number
        minimum: 64
        maximum: 10000
        default: 512.0
        description: >-
          side of the two-colour accuracy fields (um)
      group_field_um:
        type: number
        minimum: 256
        maximum: 20000
        default: 2048.0
        description: >-
          side of the brightfield accuracy fields (um)
      n_groups:
        type: integer
        minimum: 4
        maximum: 100000
        default: 60
        description: >-
          ace2 groups in the brightfield accuracy study (count)
      n_cells:
        type: integer
        minimum: 1
        maximum: 1000
        default: 6
        description: >-
          cells in the bud-scar angle accuracy study (count)
