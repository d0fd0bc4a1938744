"""Rule report: the executed notebooks as one self-contained HTML page."""

from squeal_delay.io import redirect_output
from squeal_delay.pipeline.notebooks import build_report

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    build_report(snakemake.input.notebooks, snakemake.output[0], p.title, dict(p.config), p.specs, p.extensions)
