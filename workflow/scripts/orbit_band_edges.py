"""Rule orbit_band_edges: where each bounded band ends, exactly (continuation) and by the describing function."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import json
from pathlib import Path

from squeal_delay.io import write_csv
from squeal_delay.orbits.bands import EDGE_TABLE_COLUMNS
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    rows = [row for path in snakemake.input for row in json.loads(Path(path).read_text())]
    write_csv(snakemake.output[0], EDGE_TABLE_COLUMNS, rows)
