"""Rule coupled_cea: the CEA picture of one coupled model, extended by the delay."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.coupled import plot_cea
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_cea(snakemake.input.table, snakemake.input.summary), *snakemake.output)
