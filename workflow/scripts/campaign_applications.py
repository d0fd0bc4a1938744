"""Rule campaign_applications: every sound-pressure recording's applications, gathered (the small tables only)
and each squeal matched to the mode sheet's onset frequencies within the stated tolerance."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.noise_test import (
    APPLICATION_TABLE_COLUMNS,
    MATCH_COLUMNS,
    gather_application_tables,
    match_squeals,
)
from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.modesheet import propensity_table, read_mode_sheet

with job(snakemake):
    rows = gather_application_tables(snakemake.input.applications)
    table = propensity_table(read_mode_sheet(snakemake.input.mode_sheet))
    noise = snakemake.params.specs["campaign"].noise
    matched = match_squeals(rows, table, noise.match_tolerance_rel, snakemake.params.given)
    write_csv(snakemake.output[0], APPLICATION_TABLE_COLUMNS + MATCH_COLUMNS, matched)
