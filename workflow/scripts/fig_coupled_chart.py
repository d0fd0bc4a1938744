"""Rule coupled_chart: the exact (mu, tau) chart of one coupled model."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.coupled import plot_friction_chart
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    i = snakemake.input
    save_figure(plot_friction_chart(i.counts, i.curves, i.summary), *snakemake.output)
