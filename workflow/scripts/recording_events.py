"""Rule recording_events: the squeal events of one recording of the campaign (one row each)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.recordings import RECORDING_EVENT_COLUMNS, recording_event_rows
from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    s = snakemake.params.specs
    tf, recording = s["timefreq"], s["recording"]
    rows = recording_event_rows(recording, tf.metrics_window_s, tf.hop_s, s["campaign"].threshold)
    write_csv(snakemake.output[0], RECORDING_EVENT_COLUMNS, rows)
    print(f"{recording.name}: {len(rows)} event(s)")
