"""Rule report: the executed notebooks as one self-contained HTML page."""

from squeal_delay.pipeline.jobs import job
from squeal_delay.pipeline.notebooks import build_report

with job(snakemake):
    p = snakemake.params
    build_report(snakemake.input.notebooks, snakemake.output[0], p.title, dict(p.config), p.specs, p.extensions)
