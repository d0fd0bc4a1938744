"""Rule stability_scan: unstable-root counts over the delay by both methods, and the rightmost root."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import sys
from functools import partial

from tqdm import tqdm

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.checks import SCAN_COLUMNS, stability_scan

with job(snakemake):
    s = snakemake.params.specs
    bar = partial(tqdm, desc="stability scan", unit="delay", mininterval=1.0, file=sys.stderr)
    rows = stability_scan(s["mode"], s["stability"].tau_max_s, s["stability"].scan_points, progress=bar)
    write_csv(snakemake.output[0], SCAN_COLUMNS, rows)
    print(f"{sum(r['counts_agree'] for r in rows)} of {len(rows)} delays: the two counts agree")
