"""Rule campaign_events: every recording's events, gathered (the small event tables only, never the
signals) and matched to the mode sheet's onset frequencies."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.recordings import CAMPAIGN_COLUMNS, gather_event_tables, match_modes
from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.modesheet import propensity_table, read_mode_sheet

with job(snakemake):
    rows = gather_event_tables(snakemake.input.events)
    table = propensity_table(read_mode_sheet(snakemake.input.mode_sheet))
    write_csv(snakemake.output[0], CAMPAIGN_COLUMNS, match_modes(rows, table, snakemake.params.given))
