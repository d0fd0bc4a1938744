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
        minimum: 1.0e-3
        maximum: 1.0e+6
        default: 1500.0
        description: natural frequency f_n in Hz, 1e-3 <= value <= 1e6 (the floor keeps omega_n^4 far from underflow)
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
  mode_sheet:
    type: string
    minLength: 1
    maxLength: 4096
    default: config/modes.tsv
    description: path of the mode sheet, a tab-separated file with one row per mode (see workflow/schemas/modes.schema.yaml)
  modes:
    type: object
    description: analysis of every mode of the mode sheet
    additionalProperties: false
    default: {}
    properties:
      tau_max_periods:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 6.0
        description: per mode, the crossing table and chart span 0 < tau <= this many natural periods, 0 < value <= 1000
      chart_tau_points:
        type: integer
        minimum: 2
        maximum: 20000
        default: 400
        description: delays across a mode's chart, an integer 2..20000
      chart_coupling_points:
        type: integer
        minimum: 2
        maximum: 20000
        default: 400
        description: values of k_n across a mode's chart, an integer 2..20000
      chart_coupling_factor:
        type: number
        exclusiveMinimum: 1
        maximum: 1.0e+6
        default: 10.0
        description: a mode's chart spans k_n / factor .. k_n * factor (log spaced), 1 < value <= 1e6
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
  simulation:
    type: object
    additionalProperties: false
    default: {}
    properties:
      dt_s:
        type: number
        minimum: 1.0e-9
        maximum: 0.001
        default: 1.0e-5
        description: time step in s, 1e-9 <= value <= 1e-3 (and <= every delay)
      history:
        enum: [hermite, linear]
        default: hermite
        description: interpolation of the delayed state, hermite or linear
      excitation:
        type: object
        additionalProperties: false
        default: {}
        properties:
          amplitude_m_s2: {type: number, default: 100.0, description: "pulse amplitude in m/s^2"}
          start_s: {type: number, minimum: 0, default: 0.01, description: "pulse start in s, >= 0"}
          width_s: {type: number, exclusiveMinimum: 0, default: 1.0e-4, description: "pulse width in s, > 0"}
      linear:
        type: object
        additionalProperties: false
        default: {}
        properties:
          duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.6, description: "run length in s, 0 < value <= 100"}
          unstable_delays_s: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, default: [0.000292], description: "delays of Fig 12 in s (at least one)"}
          stable_delays_s: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, default: [0.000290, 0.00082], description: "delays of Fig 13 in s (at least one)"}
          table_delays_s:
            type: object
            additionalProperties: false
            default: {start: 0.000292, stop: 0.00081, points: 12}
            properties:
              start: {type: number, exclusiveMinimum: 0, description: "first delay in s"}
              stop: {type: number, exclusiveMinimum: 0, description: "last delay in s"}
              points: {type: integer, minimum: 1, maximum: 10000, description: "number of delays 1..10000"}
          table_duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.3, description: "run length in s, 0 < value <= 100"}
          fit_window_s: {type: number, exclusiveMinimum: 0, default: 0.1, description: "fitted tail of each run in s"}
      contact:
        type: object
        additionalProperties: false
        default: {}
        properties:
          delay_s: {type: number, exclusiveMinimum: 0, default: 0.0003, description: "delay of Fig 16 in s"}
          normal_force_N: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, default: 50.0, description: "preload N0 in N, 0 < value <= 1e9"}
          friction_coefficient: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.3, description: "friction coefficient, 0 < value <= 10 (assumed)"}
          modal_mass_kg: {type: number, minimum: 1.0e-9, maximum: 1.0e+6, default: 0.1, description: "modal mass in kg, 1e-9 <= value <= 1e6 (assumed)"}
          duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.4, description: "run length in s, 0 < value <= 100"}
      preload:
        type: object
        additionalProperties: false
        default: {}
        properties:
          start_N: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, default: 10.0, description: "smallest preload in N, 0 < value <= 1e9"}
          stop_N: {type: number, exclusiveMinimum: 0, maximum: 1.0e+9, default: 200.0, description: "largest preload in N, 0 < value <= 1e9"}
          points: {type: integer, minimum: 2, maximum: 10000, default: 20, description: "number of preloads 2..10000"}
          duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.5, description: "run length in s, 0 < value <= 100"}
          settle_s: {type: number, minimum: 0, default: 0.3, description: "time after which the amplitude is read, s"}
  disappearance:
    type: object
    additionalProperties: false
    default: {}
    properties:
      excitation_start_s: {type: number, minimum: 0, default: 0.05, description: "impulse time in s, >= 0"}
      tau_initial_s: {type: number, exclusiveMinimum: 0, default: 0.0003, description: "delay before the ramp in s, > 0"}
      ramp_start_s: {type: number, minimum: 0, default: 0.2, description: "ramp start in s, >= 0"}
      ramp_rate_s_per_s: {type: number, default: -1.0e-4, description: "ramp rate in s/s, nonzero, towards tau_final_s"}
      tau_final_s: {type: number, exclusiveMinimum: 0, default: 0.00028, description: "delay after the ramp in s, > 0"}
      duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.8, description: "run length in s, 0 < value <= 100"}
      bounded_window_s: {type: array, items: {type: number, minimum: 0}, minItems: 2, maxItems: 2, default: [0.15, 0.2], description: "[start, end] in s where the bounded level is read"}
      fade_thresholds_rel: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, default: [0.1, 0.01, 0.001], description: "levels between 0 and 1 of the bounded envelope"}
      rising:
        type: object
        additionalProperties: false
        default: {}
        properties:
          tau_initial_s: {type: number, exclusiveMinimum: 0, default: 0.00028, description: "delay before the ramp in s, > 0"}
          ramp_start_s: {type: number, minimum: 0, default: 0.2, description: "ramp start in s, >= 0"}
          ramp_rate_s_per_s: {type: number, default: 1.0e-4, description: "ramp rate in s/s, nonzero"}
          tau_final_s: {type: number, exclusiveMinimum: 0, default: 0.0003, description: "delay after the ramp in s, > 0"}
          duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1.0, description: "run length in s, 0 < value <= 100"}
  timefreq:
    type: object
    additionalProperties: false
    default: {}
    properties:
      window_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.2, description: "spectrogram window of the figures in s, 0 < value <= 100"}
      hop_s: {type: number, exclusiveMinimum: 0, default: 0.005, description: "spectrogram hop in s, > 0"}
      metrics_window_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.05, description: "spectrogram window of the metrics in s, 0 < value <= 100"}
      detail_halfwidth_s: {type: number, exclusiveMinimum: 0, default: 0.05, description: "half-width of the detail panels in s, > 0"}
      signal:
        type: object
        additionalProperties: false
        default: {}
        properties:
          path: {type: string, minLength: 1, maxLength: 4096, default: data/test_signal/test_signal.csv, description: "a recording: .csv, .tsv, .txt, .parquet, .wav, .flac, .tdms, .mf4, .mdf, .uff, .unv or .npy (a path of at most 4096 characters)"}
          column: {type: [string, "null"], maxLength: 200, default: accel_m_s2, description: "the channel: a column name (CSV, TSV, Parquet), a channel name or group/channel (TDMS, MDF4), a number from 1 (WAV, FLAC, UFF); null: the first that is not time; at most 200 characters"}
          time_unit: {enum: [s, ms, us, ns, null], default: null, description: "unit of a table's time column (null: from its name, e.g. 'Time [ms]', else s)"}
          sampling_rate_hz: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "sampling rate in Hz (needed for .npy)"}
          label: {type: string, maxLength: 200, default: "stand-in test signal (synthetic, not the paper's measurement)", description: "what the report calls the signal, at most 200 characters"}
  maps:
    type: object
    additionalProperties: false
    default: {}
    properties:
      parameter: {enum: [coupling, normal_force], default: coupling, description: "second map axis: coupling or normal_force"}
      start: {type: number, exclusiveMinimum: 0, default: 5.0e+5, description: "first parameter value, > 0"}
      stop: {type: number, exclusiveMinimum: 0, default: 1.2e+8, description: "last parameter value, > start"}
      points: {type: integer, minimum: 2, maximum: 5000, default: 200, description: "parameter values, 2..5000"}
      spacing: {enum: [linear, log], default: log, description: "linear or log"}
      tau_min_s: {type: number, exclusiveMinimum: 0, default: 1.0e-5, description: "smallest delay in s, >= dt_s"}
      tau_max_s: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.0012, description: "largest delay in s, <= 0.1"}
      tau_points: {type: integer, minimum: 2, maximum: 5000, default: 200, description: "delays, 2..5000"}
      min_duration_s: {type: number, exclusiveMinimum: 0, default: 0.1, description: "shortest run in s, > 0"}
      max_duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 3.0, description: "longest run in s, <= 100"}
      bound_factor: {type: number, exclusiveMinimum: 1, default: 100.0, description: "unbounded past this multiple of the opening amplitude, > 1"}
      window_s: {type: number, exclusiveMinimum: 0, default: 0.005, description: "settling window in s, > 0"}
      tol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 1.0e-3, description: "settling tolerance, 0..1"}
      shards: {type: integer, minimum: 1, maximum: 1000, default: 2, description: "number of shard jobs, 1..1000 and at most the map's cells"}
      threads_per_shard: {type: integer, minimum: 1, maximum: 1024, default: 1, description: "threads per shard job"}
      mem_mb_per_shard: {type: integer, minimum: 100, default: 2000, description: "memory per shard job in MB"}
      runtime_min_per_shard: {type: integer, minimum: 1, default: 30, description: "runtime per shard job in minutes"}
  paper:
    type: object
    additionalProperties: false
    default: {}
    properties:
      table1:
        type: string
        minLength: 1
        maxLength: 4096
        default: data/paper/table1.csv
        description: path of the transcribed Table 1 (relative to the working directory)
      rekasius_pairs:
        type: string
        minLength: 1
        maxLength: 4096
        default: data/paper/rekasius_pairs.csv
        description: path of the transcribed (omega, T) pairs
  orbits:
    type: object
    description: squeal limit cycles as periodic orbits (squeal_delay.orbits) at the mode and the contact of simulation.contact
    additionalProperties: false
    default: {}
    properties:
      delay_from_s: {type: number, exclusiveMinimum: 0, default: 0.00025, description: "first delay of the branch in tau, s, > 0"}
      delay_to_s: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.0012, description: "last delay of the branch in tau, s, > delay_from_s and at most 12 periods of the mode"}
      coupling_from: {type: number, minimum: -1.0e+14, maximum: 1.0e+14, default: 5.0e+5, description: "first k_n of the branch in k_n (at simulation.contact.delay_s), 1/s^2"}
      coupling_to: {type: number, minimum: -1.0e+14, maximum: 1.0e+14, default: 1.2e+8, description: "last k_n of the branch in k_n, 1/s^2, > coupling_from"}
      points: {type: integer, minimum: 2, maximum: 2000, default: 120, description: "evenly spaced orbits per branch in the tables and figures, 2..2000"}
      check_points: {type: integer, minimum: 0, maximum: 200, default: 8, description: "long simulations per bounded band, the figures' dots, 0..200"}
      check_duration_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 4.0, description: "longest of those simulations, s"}
      check_dt_s: {type: number, exclusiveMinimum: 0, maximum: 1.0e-4, default: 1.0e-6, description: "their step, s (smaller than simulation.dt_s: the kink of max() limits the engine's accuracy)"}
  campaign:
    type: object
    description: a test campaign (Sec. 5 for many recordings) - the squeal events of every recording of a recording sheet
    additionalProperties: false
    default: {}
    properties:
      sheet:
        type: [string, "null"]
        minLength: 1
        maxLength: 4096
        default: null
        description: "recording sheet, tab-separated (see workflow/schemas/recordings.schema.yaml); null: the bundled stand-in campaign, written at build time"
      threshold:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: "absolute detection threshold, the tonal amplitude in the recordings' unit; null: 20 dB over the broadband noise of each recording"
      threads_per_job: {type: integer, minimum: 1, maximum: 64, default: 1, description: "threads per recording job, 1..64"}
      mem_mb_per_job: {type: integer, minimum: 100, maximum: 1000000, default: 2000, description: "memory per recording job in MB"}
      runtime_min_per_job: {type: integer, minimum: 1, maximum: 100000, default: 10, description: "runtime per recording job in minutes"}
      noise:
        type: object
        description: "the recordings of sound pressure (quantity sound_pressure in the sheet), their brake applications judged as SAE J2521 counts squeal (docs/noise.md)"
        additionalProperties: false
        default: {}
        properties:
          threshold_dBA: {type: number, minimum: -50, maximum: 200, default: 70.0, description: "an application squeals from LAFmax >= this level, dB(A) re 20 uPa (SAE J2521: 70)"}
          band_hz:
            type: [array, "null"]
            items: {type: number, exclusiveMinimum: 0}
            minItems: 2
            maxItems: 2
            default: null
            description: "the squeal band [low, high] in Hz for every recording; null: by each recording's rig (corner 1250-16000, no_corner 2000-16000)"
          window_s: {type: number, minimum: 0.05, maximum: 10, default: 0.5, description: "the window around the level's peak whose spectrum gives the dominant tone, s (0.5: 4 Hz resolution)"}
          min_length_s: {type: number, minimum: 0, maximum: 100000, default: 0.5, description: "applications shorter than this are dropped, s (at least window_s)"}
          hold_off_s: {type: number, minimum: 0, maximum: 100000, default: 0.5, description: "trigger spans closer than this are one application, s"}
          match_tolerance_rel: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1, description: "a squeal is matched to the nearest predicted mode when its tone lies within this fraction of the mode's onset frequency"}
          pressure_bins: {type: [array, "null"], items: {type: number}, minItems: 2, default: null, description: "bin edges of the brake pressure (mean over an application), the channels' unit, ascending; null: auto_bins equal bins"}
          speed_bins: {type: [array, "null"], items: {type: number}, minItems: 2, default: null, description: "bin edges of the speed at an application's start, the channels' unit, ascending; null: auto_bins equal bins"}
          temperature_bins: {type: [array, "null"], items: {type: number}, minItems: 2, default: null, description: "bin edges of the temperature at an application's start, the channels' unit, ascending; null: auto_bins equal bins"}
          auto_bins: {type: integer, minimum: 1, maximum: 100, default: 4, description: "equal bins over the test's range of a condition whose edges are null, 1..100"}
  coupled:
    type: object
    description: coupled modes (beyond the paper) - every model of a models sheet, n degrees of freedom with friction and delay
    additionalProperties: false
    default: {}
    properties:
      sheet:
        type: string
        minLength: 1
        maxLength: 4096
        default: config/coupled/models.tsv
        description: the models sheet, tab-separated (see src/squeal_delay/schemas/models.schema.yaml)
      chart_friction_points: {type: integer, minimum: 2, maximum: 2000, default: 120, description: "friction coefficients across a model's (mu, tau) chart, 2..2000"}
      chart_delay_points: {type: integer, minimum: 2, maximum: 2000, default: 300, description: "delays across a model's (mu, tau) chart, 2..2000"}
      cea_friction_points: {type: integer, minimum: 2, maximum: 2000, default: 241, description: "friction coefficients of the delay-free CEA picture, 2..2000"}
      cea_delay_friction_points: {type: integer, minimum: 2, maximum: 500, default: 41, description: "friction coefficients of each delayed CEA picture (a collocation per point), 2..500"}
      cea_roots: {type: integer, minimum: 1, maximum: 20, default: 4, description: "rightmost roots with Im s >= 0 shown per friction coefficient, 1..20"}
      runs:
        type: object
        description: "the time runs of each model with a run_delay_s in the models sheet: a linear run, and one with contact separation where its model file names contacts"
        additionalProperties: false
        default: {}
        properties:
          dt_s: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 5.0e-6, description: "the runs' step, s (small enough for each model's fastest root and at most its run delay)"}
          scheme: {type: string, enum: [rk4, rk6], default: rk4, description: "rk4 (Hermite history) or rk6 (quintic history)"}
          linear_duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.3, description: "length of the linear run, s (it grows without bound where the model squeals)"}
          contact_duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1.5, description: "length of the run with contact separation, s (long enough for its cycle to settle)"}
          pulse_N: {type: number, default: 100.0, description: "the force pulse on the sheet's run_pulse_dof, N"}
          pulse_start_s: {type: number, minimum: 0, default: 0.01, description: "when the pulse starts, s"}
          pulse_width_s: {type: number, exclusiveMinimum: 0, default: 1.0e-4, description: "how long it lasts, s"}
          window_s: {type: number, exclusiveMinimum: 0, default: 0.1, description: "the last window of each run: the linear fit, the settled cycle, s"}
      maps:
        type: object
        description: "the coupled propensity maps of each model whose file names contacts: runs with contact separation over (friction coefficient, delay) and over (delay, preload), dealt to shards"
        additionalProperties: false
        default: {}
        properties:
          friction_points: {type: integer, minimum: 2, maximum: 1000, default: 24, description: "friction coefficients over the sheet's friction_from .. friction_to, 2..1000"}
          delay_points: {type: integer, minimum: 2, maximum: 1000, default: 24, description: "delays over (0, tau_max_s] of the sheet, evenly spaced, 2..1000"}
          preload_points: {type: integer, minimum: 2, maximum: 1000, default: 12, description: "preloads of the preload map, log spaced, 2..1000"}
          preload_factor_from: {type: number, exclusiveMinimum: 0, default: 0.25, description: "the preload map's smallest preload, as a factor of the model file's"}
          preload_factor_to: {type: number, exclusiveMinimum: 0, default: 4.0, description: "its largest, as a factor of the model file's"}
          dt_s: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 5.0e-6, description: "the runs' step, s (RK4, Hermite history); at most the smallest delay"}
          min_duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 2.0, description: "the shortest run an unstable cell gets, s (it stops sooner once settled, unbounded or decayed)"}
          max_duration_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 3.0, description: "the longest, s (and the length of each stable check)"}
          bound_factor: {type: number, exclusiveMinimum: 1, default: 100.0, description: "unbounded once any |x| passes this many times the smallest opening displacement N0 / kappa"}
          window_s: {type: number, exclusiveMinimum: 0, default: 0.02, description: "the statistics window, s; it should hold several cycles (the pitch is read over one)"}
          tol: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 1.0e-3, description: "settled when the peaks of four windows agree within tol"}
          pulse_N: {type: number, default: 100.0, description: "the force pulse on the sheet's run_pulse_dof, N"}
          pulse_start_s: {type: number, minimum: 0, default: 0.01, description: "when the pulse starts, s"}
          pulse_width_s: {type: number, exclusiveMinimum: 0, default: 1.0e-4, description: "how long it lasts, s"}
          check_cells: {type: integer, minimum: 0, maximum: 100, default: 8, description: "stable cells run as the check that the exact chart's stable cells decay"}
          shards: {type: integer, minimum: 1, maximum: 10000, default: 2, description: "jobs per map (each a one-thread job); raise for a cluster"}
      orbits:
        type: object
        description: "the limit cycles of each model whose file names contacts: the branches of periodic orbits over the delay at the file's friction coefficient, born at the exact crossings or through the orbit at the sheet's run delay"
        additionalProperties: false
        default: {}
        properties:
          first_delay_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.01, description: "the delay range starts at this share of the sheet's tau_max_s"}
          max_step: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: "the continuation's largest step (arclength over the scaled period, 1 / amplitude and delay)"}
          waveform_points: {type: integer, minimum: 16, maximum: 100000, default: 256, description: "points of the period of the orbit at the run delay that is written"}
  report:
    type: object
    additionalProperties: false
    default: {}
    properties:
      title:
        type: string
        maxLength: 200
        default: "squeal-delay: reproduction of Chen et al. (2008)"
        description: title of the HTML report, at most 200 characters
