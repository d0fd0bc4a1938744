$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  One row of the recording sheet (config/recordings.tsv): a recording of a test campaign and how to read it.
  The sheet is tab-separated with a header line; the columns below, in any order. Rows whose first cell
  starts with # are comments. A path is relative to the working directory.
type: object
additionalProperties: false
required: [recording, path]
properties:
  recording:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$"
    description: >-
      the recording's name, unique in the sheet, used in file names: letters, digits, '_', '.', '-', starting
      with a letter or digit, at most 100 characters
  path:
    type: string
    minLength: 1
    maxLength: 4096
    description: the file (.csv .tsv .txt .parquet .wav .flac .tdms .mf4 .mdf .uff .unv .npy), at most 4096 characters
  channel:
    type: string
    maxLength: 200
    description: >-
      the channel: a column name (CSV, TSV, Parquet), a channel name or group/channel (TDMS, MDF4), a number from 1
      (WAV, FLAC, UFF); empty: the first that is not time
  column:
    type: string
    maxLength: 200
    description: another name for channel (give one of the two)
  time_unit:
    type: string
    pattern: "^(s|ms|us|ns)$"
    description: "unit of a table's time column: s, ms, us or ns (empty: from the column's name, else s)"
  sampling_rate_hz:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e+7
    description: sampling rate in Hz, 0 < value <= 1e7 (needed for NPY and tables without a time column)
  label:
    type: string
    maxLength: 200
    pattern: "^[^\\x00-\\x1f\\x7f]*$"
    description: free text shown in the report, at most 200 characters and no control characters
  mode:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}$"
    description: "the mode of the mode sheet known to squeal in this recording (empty: the nearest in frequency)"
  quantity:
    type: string
    pattern: "^(acceleration|sound_pressure)$"
    description: >-
      what the channel measures: acceleration (m/s^2, or V with a sensitivity in V/(m/s^2); its squeal events are
      found as in Sec. 5) or sound_pressure (Pa, or V with a sensitivity in V/Pa; its brake applications are judged
      as SAE J2521 counts squeal); empty: acceleration
  sensitivity:
    type: number
    minimum: 1.0e-12
    maximum: 1.0e+6
    description: >-
      the transducer's sensitivity for a channel in V (or mV): V/Pa for sound pressure, V/(m/s^2) for acceleration,
      1e-12 .. 1e6; empty: the channel is in Pa or m/s^2, or in the unit its file names
  trigger_channel:
    type: string
    maxLength: 200
    description: >-
      the channel that marks the brake applications (brake pressure, speed) of a sound_pressure recording, named as
      channel is; give trigger_above with it; empty: the whole record is one application
  trigger_above:
    type: number
    description: an application is where the trigger channel exceeds this value (the channel's unit)
  pressure_channel:
    type: string
    maxLength: 200
    description: the brake pressure channel of a sound_pressure recording, read at each application's start and averaged over it
  speed_channel:
    type: string
    maxLength: 200
    description: the speed channel, read as pressure_channel
  temperature_channel:
    type: string
    maxLength: 200
    description: the brake (rotor or pad) temperature channel, read as pressure_channel
  rig:
    type: string
    pattern: "^(corner|no_corner)$"
    description: >-
      the test rig of a sound_pressure recording, which sets SAE J2521's squeal band: corner (a full suspension
      corner or axle, 1.25-16 kHz) or no_corner (2-16 kHz); empty: corner
