"""Rules fig12, fig13: displacement over time of linear runs."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_runs
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_runs(list(snakemake.input), snakemake.params.title), *snakemake.output)
