"""Rules chart_tau_coupling, chart_tau_frequency, mode_chart: the exact stability chart with its crossing curves."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.stability import plot_chart
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    i = snakemake.input
    save_figure(plot_chart(i.counts, i.axes, i.curves), *snakemake.output)
