$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  One row of the models sheet (config/coupled/models.tsv): a coupled model of n degrees of freedom with friction,
  and the ranges over which the pipeline analyses it. The sheet is tab-separated with a header line; the columns
  below, in any order. Rows whose first cell starts with # are comments. A path is relative to the working
  directory.
type: object
additionalProperties: false
required: [model, file, tau_max_s, friction_from, friction_to]
properties:
  model:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$"
    description: >-
      the model's name, unique in the sheet, used in file names: letters, digits, '_', '.', '-', starting with
      a letter or digit, at most 100 characters
  file:
    type: string
    minLength: 1
    maxLength: 4096
    description: >-
      the model file (YAML or JSON, keys mass_kg, damping_N_s_per_m, stiffness_N_per_m and friction), at most 4096
      characters
  tau_max_s:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0
    description: the crossing table and the (mu, tau) chart span 0 < tau <= tau_max_s (s), 0 < value <= 1
  friction_from:
    type: number
    minimum: 0
    maximum: 100
    description: the smallest friction coefficient of the CEA picture and the (mu, tau) chart, 0 <= value <= 100
  friction_to:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    description: the largest friction coefficient of the CEA picture and the (mu, tau) chart, > friction_from, <= 100
  cea_delays_s:
    type: string
    maxLength: 200
    pattern: "^[0-9eE.+, -]*$"
    description: >-
      the delays (s) at which the CEA picture is drawn again, besides tau = 0: up to 4 numbers > 0, separated by
      commas (optional; empty: tau_max_s / 4)
  label:
    type: string
    maxLength: 200
    pattern: "^[^\\x00-\\x1f\\x7f]*$"
    description: free text shown in the report, at most 200 characters and no control characters (optional)
  run_delay_s:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0
    description: >-
      the delay (s) of the model's time runs (coupled_run): a linear run, and a run with contact separation where
      the model file names its contacts; 0 < value <= 1, at least the runs' step (optional; empty: no runs)
  run_pulse_dof:
    type: string
    maxLength: 100
    description: "the degree of freedom (its name) the runs' force pulse acts on (optional; empty: the first)"
