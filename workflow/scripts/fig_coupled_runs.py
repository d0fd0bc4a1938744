"""Rule coupled_runs: a coupled model's linear run against its rightmost root, and its bounded cycle."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import read_columns
from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.coupled import plot_coupled_runs
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    runs = {
        ("contact" if p.endswith("run_contact.parquet") else "linear"): read_columns(p) for p in snakemake.input.runs
    }
    save_figure(plot_coupled_runs(runs, snakemake.input.summary), *snakemake.output)
