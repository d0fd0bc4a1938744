"""Rule tf_comparison: each metric for the simulation and for the measured (stand-in) signal, and the difference."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import json
from pathlib import Path

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.signals.timefreq import COMPARISON_COLUMNS, compare_metrics

with job(snakemake):
    sim = json.loads(Path(snakemake.input.simulation).read_text())
    sig = json.loads(Path(snakemake.input.signal).read_text())
    write_csv(snakemake.output[0], COMPARISON_COLUMNS, compare_metrics(sim, sig))
