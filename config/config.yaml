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

# The paper's printed values, transcribed (see data/paper/README.md).
paper:
  table1: data/paper/table1.csv
  rekasius_pairs: data/paper/rekasius_pairs.csv

report:
  title: "squeal-delay: reproduction of Chen et al. (2008)"
