"""Rule recording_applications: the brake applications of one sound-pressure recording, judged as SAE J2521
counts squeal (one row each)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.noise_test import APPLICATION_TABLE_COLUMNS, recording_application_rows
from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    s = snakemake.params.specs
    recording = s["recording"]
    rows = recording_application_rows(recording, s["campaign"].noise)
    write_csv(snakemake.output[0], APPLICATION_TABLE_COLUMNS, rows)
    print(f"{recording.name}: {len(rows)} application(s), {sum(r['squeal'] for r in rows)} squeal(s)")
