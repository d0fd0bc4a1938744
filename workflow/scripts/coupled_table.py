"""Rule coupled_table: one row per model of the models sheet (delay margin, onset, flutter boundary)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import json
from pathlib import Path

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.coupled_models import TABLE_COLUMNS, table_row

with job(snakemake):
    s = snakemake.params.specs
    i = snakemake.input
    rows = [
        table_row(item, json.loads(Path(a).read_text()), json.loads(Path(b).read_text()))
        for item, a, b in zip(s["models"], i.stability, i.cea)
    ]
    write_csv(snakemake.output[0], TABLE_COLUMNS, rows)
