"""Execute a parameterized notebook with papermill and store it normalized (no times, no paths)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.pipeline.notebooks import execute_notebook

with job(snakemake):
    execute_notebook(snakemake.input.notebook, snakemake.output[0], dict(snakemake.params.parameters))
