$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  One row of the mode sheet (config/modes.tsv): a vibration mode of Eq. (1). The sheet is tab-separated
  with a header line; the columns below, in any order. Rows whose first cell starts with # are comments.
type: object
additionalProperties: false
required: [mode, natural_frequency_hz, damping_ratio, coupling_per_s2]
properties:
  mode:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$"
    description: >-
      the mode's name, unique in the sheet, used in file names: letters, digits, '_', '.', '-', starting with
      a letter or digit, at most 100 characters
  natural_frequency_hz:
    type: number
    minimum: 1.0e-3
    maximum: 1.0e+6
    description: natural frequency f_n in Hz, 1e-3 <= value <= 1e6 (the floor keeps omega_n^4 far from underflow)
  damping_ratio:
    type: number
    minimum: 0
    maximum: 10
    description: damping ratio zeta, 0 <= value <= 10 (n = zeta 2 pi f_n)
  coupling_per_s2:
    type: number
    minimum: -1.0e+14
    maximum: 1.0e+14
    description: integrated coefficient k_n in 1/s^2, -1e14 <= value <= 1e14
  label:
    type: string
    maxLength: 200
    pattern: "^[^\\x00-\\x1f\\x7f]*$"
    description: free text shown in the report, at most 200 characters and no control characters (optional)
