# squeal-delay pipeline configuration. Units are in the key names (SI).
# Validated against workflow/schemas/config.schema.yaml before any job starts;
# override keys with `snakemake --config ...` or a second file with `--configfile`.

# The mode of Eq. (1): the paper's example of Sec. 3.1
# (omega_n = 2 pi 1500 rad/s, n = 0.005 omega_n, k_n = 3e7).
mode:
  natural_frequency_hz: 1500.0
  damping_ratio: 0.005      # n = damping_ratio * 2 pi natural_frequency_hz
  coupling_per_s2: 3.0e+7   # k_n; the paper writes N/m, per unit mass it is 1/s^2

# The direct method (Sec. 2.2) and Table 1 (Sec. 3.1).
stability:
  tau_max_s: 0.0035         # crossings with 0 < tau <= tau_max_s go into Table 1
  scan_points: 351          # delays 0..tau_max_s at which the spectral check counts roots

# Sensitivity sweeps (Sec. 3.2-3.4, Figs 7-10): one parameter swept, the others from `mode`.
# The ranges contain the analytic boundaries (delay-independent stability, instability at tau = 0).
sweeps:
  natural_frequency:
    start: 700.0            # Hz
    stop: 3000.0
    points: 2001
    spacing: linear
  damping_ratio:
    start: 0.0005
    stop: 0.25
    points: 2001
    spacing: log
  coupling:
    start: 5.0e+5           # 1/s^2
    stop: 1.2e+8
    points: 2001
    spacing: log

# Fig 14 (Sec. 4.1): the rightmost root followed over the delay between the first two crossings.
onset_vs_delay:
  start_s: 0.000292
  stop_s: 0.00081
  points: 519

# Exact stability charts: unstable-root count over (tau, k_n) and (tau, f_n), axes from `sweeps`.
charts:
  tau_max_s: 0.004
  tau_points: 1000
  parameter_points: 1000
  marked_delays_s: [0.000290, 0.000292, 0.0003, 0.00082]   # the delays simulated in Figs 12, 13, 16

# Simulations (Sec. 4.1, 4.2.1). The paper uses Simulink's ode4 (RK4) at dt = 1e-5 s.
simulation:
  dt_s: 1.0e-5
  history: hermite          # hermite (4th order) or linear (Simulink's ode4 + Transport Delay, 2nd order)
  # ASSUMPTION: the paper makes its impulse from two steps (Sec. 4.1) without giving their size or timing.
  excitation:
    amplitude_m_s2: 100.0
    start_s: 0.01
    width_s: 1.0e-4
  linear:                   # Figs 12, 13 and the frequency table
    duration_s: 0.6
    unstable_delays_s: [0.000292]          # Fig 12
    stable_delays_s: [0.000290, 0.00082]   # Fig 13
    table_delays_s: {start: 0.000292, stop: 0.00081, points: 12}
    table_duration_s: 0.3
    fit_window_s: 0.1       # the last 0.1 s of each run is fitted (the transient has decayed)
  # ASSUMPTION: the paper gives the preload (50 N, Fig 16) but neither the friction coefficient nor the
  # modal mass; mu = 0.3 and m = 0.1 kg put the contact stiffness kappa = k_n m / mu = 1e7 N/m inside the
  # 1e6-1e8 N/m range the paper cites (Sec. 3.1).
  contact:
    delay_s: 0.0003
    normal_force_N: 50.0
    friction_coefficient: 0.3
    modal_mass_kg: 0.1
    duration_s: 0.4
  preload:                  # Fig 17: amplitude against preload
    start_N: 10.0
    stop_N: 200.0
    points: 20
    duration_s: 0.5
    settle_s: 0.3

# Sec. 4.2.2 (Figs 18-20): the delay changes with time, with contact separation (constants of `simulation.contact`).
disappearance:
  excitation_start_s: 0.05
  tau_initial_s: 0.0003
  ramp_start_s: 0.2
  ramp_rate_s_per_s: -1.0e-4   # tau falls 0.1 ms per second: it crosses 0.000291 s at about 0.29 s
  tau_final_s: 0.00028
  duration_s: 0.8
  bounded_window_s: [0.15, 0.2]          # where the bounded level is read
  fade_thresholds_rel: [0.1, 0.01, 0.001] # envelope levels (of the bounded level) the prediction is timed at
  # the paper's other possibility: the delay rises through the threshold and squeal starts
  rising:
    tau_initial_s: 0.00028
    ramp_start_s: 0.2
    ramp_rate_s_per_s: 1.0e-4
    tau_final_s: 0.0003
    duration_s: 1.0

# Time-frequency analysis (Sec. 5, Figs 21-23).
timefreq:
  window_s: 0.2        # Hann window of the figures' spectrograms: 5 Hz resolution near 1.7 kHz
  hop_s: 0.005
  metrics_window_s: 0.05   # spectrogram window the metrics use to find the band
  detail_halfwidth_s: 0.05 # the detail panels span the bounding time +- this
  # The measured signal the simulation is compared with. The paper's (Fig 21) is not public: by default the
  # bundled stand-in (see data/test_signal/README.md). Point `path` at your own recording: CSV, TSV, Parquet,
  # WAV, FLAC, TDMS, MDF4, UFF 58, or NPY (then give sampling_rate_hz); `column` names the channel (a number
  # from 1 in a sound file), `time_unit` the unit of a time column whose name gives none.
  signal:
    path: data/test_signal/test_signal.csv
    column: accel_m_s2
    time_unit: null
    sampling_rate_hz: null
    label: "stand-in test signal (synthetic, not the paper's measurement)"

# Squeal propensity maps: contact-separation runs over (tau, k_n), in shards (one Snakemake job each).
maps:
  parameter: coupling        # the second axis: coupling (k_n) or normal_force (N0)
  start: 5.0e+5
  stop: 1.2e+8
  points: 200
  spacing: log
  tau_min_s: 1.0e-5
  tau_max_s: 0.0012
  tau_points: 200
  min_duration_s: 0.1        # run length per cell from its growth rate, clipped to [min, max]
  max_duration_s: 3.0
  bound_factor: 100.0        # unbounded once |x| passes 100 x the amplitude at which the contact opens
  window_s: 0.005            # settled when the peak |x| of four such windows agree within tol
  tol: 1.0e-3
  shards: 2                  # on 2 cores: two one-thread jobs side by side; raise for a cluster
  threads_per_shard: 1
  mem_mb_per_shard: 2000
  runtime_min_per_shard: 30

# The paper's printed values, transcribed (see data/paper/README.md).
paper:
  table1: data/paper/table1.csv
  rekasius_pairs: data/paper/rekasius_pairs.csv

# Squeal limit cycles as periodic orbits (beyond the paper; squeal_delay.orbits), at `mode` with the contact
# constants of simulation.contact: branches from their births at the chart's crossings to the end of the bounded
# band, continued in tau and in k_n (at simulation.contact.delay_s), each orbit with its Floquet multipliers.
orbits:
  delay_from_s: 0.00025
  delay_to_s: 0.0012
  coupling_from: 5.0e+5       # 1/s^2
  coupling_to: 1.2e+8
  points: 120                 # evenly spaced orbits per branch in the tables and figures
  check_points: 8             # long simulations per bounded band (the figures' dots)
  check_duration_s: 4.0       # run length cap of those simulations
  check_dt_s: 1.0e-6          # and their step: at the pipeline's 1e-5 s the kink of max() makes settled peaks jitter by 1e-4

# A test campaign: every recording of a recording sheet (one job each). An acceleration record's squeal events
# (Sec. 5) are matched to the mode sheet's onset frequencies; a sound-pressure record's brake applications are
# judged as SAE J2521 counts squeal (docs/noise.md). sheet: null runs the bundled stand-in campaign, written at
# build time: five closed-form acceleration records in five formats (data/campaign/README.md) and three sections
# of a synthetic J2521-like noise test (data/noise_test/README.md). None of it is a measurement.
campaign:
  sheet: null
  threshold: null
  threads_per_job: 1
  mem_mb_per_job: 2000
  runtime_min_per_job: 10
  noise:
    threshold_dBA: 70.0       # SAE J2521: squeal from LAFmax >= 70 dB(A)
    band_hz: null             # null: by each recording's rig (corner 1250-16000 Hz, no_corner 2000-16000 Hz)
    window_s: 0.5             # the spectrum around the level's peak that gives the dominant tone (4 Hz lines)
    min_length_s: 0.5
    hold_off_s: 0.5
    # ASSUMPTION: a squeal belongs to a predicted mode when its pitch lies within 10 % of the mode's onset
    # frequency (the paper compares one squeal with one mode, Sec. 5, and states no tolerance).
    match_tolerance_rel: 0.1
    pressure_bins: null       # bin edges in the channels' unit; null: auto_bins equal bins over the test's range
    speed_bins: null
    temperature_bins: null
    auto_bins: 4

# Coupled modes (beyond the paper): each model of the models sheet (a brake's reduced model of n degrees of
# freedom with friction, config/coupled/*.yaml) gets its exact crossing table, its CEA picture over the friction
# coefficient at tau = 0 and at the sheet's delays, its exact (mu, tau) chart and its onset mode shape.
coupled:
  sheet: config/coupled/models.tsv
  chart_friction_points: 120
  chart_delay_points: 300
  cea_friction_points: 241
  cea_delay_friction_points: 41
  cea_roots: 4
  runs:                       # for each model with a run_delay_s: a linear run, and one with contact separation
    dt_s: 5.0e-6              # where its model file names contacts (coupled-simulate's engine)
    scheme: rk4
    linear_duration_s: 0.3
    contact_duration_s: 1.5   # the bundled Hoffmann model's cycle settles within about a second
    pulse_N: 100.0
    pulse_start_s: 0.01
    pulse_width_s: 1.0e-4
    window_s: 0.1
  maps:                       # for each model whose file names contacts: runs with contact separation over
    friction_points: 24       # (mu, tau), mu over the sheet's friction range, and over (tau, N0) at the file's mu
    delay_points: 24          # tau over (0, tau_max_s] of the sheet
    preload_points: 12
    preload_factor_from: 0.25 # N0 from a quarter to four times the model file's (the bundled 100 N is ASSUMED)
    preload_factor_to: 4.0
    dt_s: 5.0e-6
    min_duration_s: 2.0       # each unstable cell runs 2 .. 3 s (its length from its growth rate) or until settled:
    max_duration_s: 3.0       # at 1 s, 153 of the 481 unstable cells of the (mu, tau) map had not settled, at 3 s 17
    bound_factor: 100.0       # unbounded past 100 x the displacement N0 / kappa that opens the contact
    window_s: 0.02            # about eight cycles of the bundled Hoffmann model's 390 Hz
    tol: 1.0e-3
    pulse_N: 100.0
    pulse_start_s: 0.01
    pulse_width_s: 1.0e-4
    check_cells: 8            # stable cells run as the check that the exact chart's stable cells decay
    shards: 2
  orbits:                     # for each model whose file names contacts: branches of limit cycles over the delay
    first_delay_fraction: 0.01  # from 1 % of the sheet's tau_max_s to tau_max_s, at the file's mu
    max_step: 0.05
    waveform_points: 256      # the orbit at the sheet's run delay, one period

report:
  title: "squeal-delay: reproduction of Chen et al. (2008)"
