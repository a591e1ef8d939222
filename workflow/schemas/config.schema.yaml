$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  tangle workflow configuration, top level. Each area section (meanfield, engine, trees, sem, ...)
  is validated by its own schema file beside this one.
type: object
additionalProperties: false
properties:
  seed:
    type: integer
    minimum: 0
    default: 20240611
    description: global seed; every stochastic result derives from (seed, scene, parameters, replicate)
