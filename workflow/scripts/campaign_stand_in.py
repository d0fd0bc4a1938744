"""Rule campaign_stand_in: the bundled stand-in campaign's recordings and their recording sheet."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from pathlib import Path

from squeal_delay.campaign.recordings import write_stand_in_campaign
from squeal_delay.io import write_text
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    write_text(snakemake.output.sheet, write_stand_in_campaign(Path(snakemake.output.sheet).parent))
