"""Rule report: the executed notebooks as one self-contained HTML page."""

from squeal_delay.io import redirect_output
from squeal_delay.notebooks import build_report

with redirect_output(snakemake.log[0]):
    build_report(snakemake.input.notebooks, snakemake.output[0], snakemake.params.title, dict(snakemake.params.config))
