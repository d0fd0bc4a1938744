"""Execute a parameterized notebook with papermill and store it normalized (no times, no paths)."""

from squeal_delay.pipeline.jobs import job
from squeal_delay.pipeline.notebooks import execute_notebook

with job(snakemake):
    execute_notebook(snakemake.input.notebook, snakemake.output[0], dict(snakemake.params.parameters))
