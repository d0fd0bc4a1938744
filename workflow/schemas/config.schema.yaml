$schema: "https://json-schema.org/draft/2020-12/schema"
description: squeal-delay pipeline configuration (SI units, unit in each key name)
type: object
$defs:
  sweep:
    type: object
    additionalProperties: false
    required: [start, stop, points]
    properties:
      start:
        type: number
        description: first swept value (in the parameter's unit), finite, < stop
      stop:
        type: number
        description: last swept value, finite, > start
      points:
        type: integer
        minimum: 2
        maximum: 10000000
        description: number of swept values, an integer 2..10000000
      spacing:
        enum: [linear, log]
        default: linear
        description: linear or log spacing (log needs start > 0)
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
  sweeps:
    type: object
    additionalProperties: false
    default: {}
    description: one-parameter sweeps of the minimum destabilizing delay
    properties:
      natural_frequency:
        $ref: "#/$defs/sweep"
        default: {start: 700.0, stop: 3000.0, points: 2001, spacing: linear}
      damping_ratio:
        $ref: "#/$defs/sweep"
        default: {start: 0.0005, stop: 0.25, points: 2001, spacing: log}
      coupling:
        $ref: "#/$defs/sweep"
        default: {start: 5.0e+5, stop: 1.2e+8, points: 2001, spacing: log}
  onset_vs_delay:
    type: object
    additionalProperties: false
    default: {}
    properties:
      start_s:
        type: number
        exclusiveMinimum: 0
        default: 0.000292
        description: first delay of the continuation in s, > 0
      stop_s:
        type: number
        exclusiveMinimum: 0
        default: 0.00081
        description: last delay of the continuation in s, > start_s
      points:
        type: integer
        minimum: 2
        maximum: 1000000
        default: 519
        description: number of delays, an integer 2..1000000
  charts:
    type: object
    additionalProperties: false
    default: {}
    properties:
      tau_max_s:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.004
        description: largest delay of the charts in s, 0 < value <= 1
      tau_points:
        type: integer
        minimum: 2
        maximum: 20000
        default: 1000
        description: delays across a chart, an integer 2..20000
      parameter_points:
        type: integer
        minimum: 2
        maximum: 20000
        default: 1000
        description: parameter values across a chart, an integer 2..20000
      marked_delays_s:
        type: array
        items: {type: number, minimum: 0}
        default: [0.000290, 0.000292, 0.0003, 0.00082]
        description: delays marked at the paper's mode on the charts, a list of numbers >= 0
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
