"""Execute a parameterized notebook with papermill and store it normalized (no times, no paths)."""

from squeal_delay.io import redirect_output
from squeal_delay.pipeline.notebooks import execute_notebook

with redirect_output(snakemake.log[0]):
    execute_notebook(snakemake.input.notebook, snakemake.output[0], dict(snakemake.params.parameters))
