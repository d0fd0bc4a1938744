"""Rule mode_stability: the crossing table (Table 1's columns) of one mode of the mode sheet."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.direct import analyse
from squeal_delay.stability.tables import STABILITY_COLUMNS, stability_rows

with job(snakemake):
    s = snakemake.params.specs
    mode = s["sheet_mode"]
    analysis = analyse(mode, s["mode_sheet"].tau_max_periods / mode.natural_frequency_hz)
    write_csv(snakemake.output[0], STABILITY_COLUMNS, stability_rows(analysis))
    print(f"{len(analysis.crossings)} crossings up to {analysis.tau_max_s} s; regime {analysis.regime}")
