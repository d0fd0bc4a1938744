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
