$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Rigid-body engine (tangle.geometry, tangle.motion): its accuracy-vs-cost study on two synthetic
  branches of ellipsoidal cells (12.8 x 6.4 um) in close contact. Lengths in um.
type: object
additionalProperties: false
properties:
  accuracy:
    type: object
    default: {}
    additionalProperties: false
    description: accuracy-vs-cost study of the overlap volume and the yes/no collision test
    properties:
      n_cells:
        type: integer
        minimum: 1
        maximum: 100
        default: 20
        description: cells per synthetic branch (count)
      spacings_um:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 5}
        minItems: 1
        default: [0.6, 0.5, 0.4, 0.3, 0.2]
        description: voxel spacings h of the body solids tried (um)
      default_spacing_um:
        type: number
        exclusiveMinimum: 0
        maximum: 5
        default: 0.4
        description: the spacing marked as default on the curves; must be one of spacings_um (um)
      n_poses:
        type: integer
        minimum: 1
        maximum: 1000
        default: 12
        description: poses near contact per overlap estimate, and per gap for collisions (count)
      reference_line_um:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.01
        description: line spacing of the exact line-integral overlap reference (um)
      target_overlap_um3:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 60.0
        description: exact overlap of the two branches at the reference pose (um^3)
      gaps_um:
        type: array
        items: {type: number, minimum: -10, maximum: 10}
        minItems: 1
        default: [-0.4, -0.2, -0.1, 0.05, 0.1, 0.2, 0.4, 0.8, 1.2, 2.0, 3.0]
        description: offsets from first contact along the approach direction for collision poses; < 0 overlaps (um)
      repeats:
        type: integer
        minimum: 1
        maximum: 10000
        default: 20
        description: timed repetitions of each query (count)
