$schema: "https://json-schema.org/draft/2020-12/schema"
description: squeal-delay pipeline configuration (SI units, unit in each key name)
type: object
additionalProperties: false
properties:
  mode:
    type: object
    description: the mode of Eq. (1)
    additionalProperties: false
    default: {}
    properties:
      natural_frequency_hz:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 1500.0
        description: natural frequency f_n in Hz, 0 < value <= 1e6
      damping_ratio:
        type: number
        minimum: 0
        maximum: 10
        default: 0.005
        description: damping ratio zeta, 0 <= value <= 10 (n = zeta 2 pi f_n)
      coupling_per_s2:
        type: number
        minimum: -1.0e+14
        maximum: 1.0e+14
        default: 3.0e+7
        description: integrated coefficient k_n in 1/s^2, -1e14 <= value <= 1e14
  stability:
    type: object
    additionalProperties: false
    default: {}
    properties:
      tau_max_s:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.0035
        description: largest delay of Table 1 in s, 0 < value <= 1
      scan_points:
        type: integer
        minimum: 2
        maximum: 100000
        default: 351
        description: number of delays of the spectral scan, an integer 2..100000
  paper:
    type: object
    additionalProperties: false
    default: {}
    properties:
      table1:
        type: string
        default: data/paper/table1.csv
        description: path of the transcribed Table 1 (relative to the working directory)
      rekasius_pairs:
        type: string
        default: data/paper/rekasius_pairs.csv
        description: path of the transcribed (omega, T) pairs
  report:
    type: object
    additionalProperties: false
    default: {}
    properties:
      title:
        type: string
        default: "squeal-delay: reproduction of Chen et al. (2008)"
        description: title of the HTML report
