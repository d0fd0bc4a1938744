"""Rule report: the executed notebooks as one self-contained HTML page."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.pipeline.notebooks import build_report

with job(snakemake):
    p = snakemake.params
    build_report(snakemake.input.notebooks, snakemake.output[0], p.title, dict(p.config), p.specs, p.extensions)
