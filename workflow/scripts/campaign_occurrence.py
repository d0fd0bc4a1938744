"""Rule campaign_occurrence: the noise test's occurrence overall, per recording, per one-third-octave band and
per bin of brake pressure, speed and temperature."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.noise_test import CAMPAIGN_OCCURRENCE_COLUMNS, campaign_occurrence, gather_application_tables
from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    rows = gather_application_tables([snakemake.input[0]])
    write_csv(
        snakemake.output[0],
        CAMPAIGN_OCCURRENCE_COLUMNS,
        campaign_occurrence(rows, snakemake.params.specs["campaign"].noise),
    )
