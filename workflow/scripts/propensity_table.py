"""Rule propensity_table: regime, tau* and onset frequency of every mode of the mode sheet."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.modesheet import PROPENSITY_COLUMNS, propensity_table, read_mode_sheet
from squeal_delay.stability.tables import rows_from_columns

with job(snakemake):
    table = propensity_table(read_mode_sheet(snakemake.input[0]))
    write_csv(snakemake.output[0], PROPENSITY_COLUMNS, rows_from_columns(table))
