"""Rules chart_tau_coupling, chart_tau_frequency: the exact stability chart with its crossing curves."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting import plot_chart, save_figure

with redirect_output(snakemake.log[0]):
    fig = plot_chart(snakemake.input.counts, snakemake.input.axes, snakemake.params.marked_delays_s)
    save_figure(fig, snakemake.output[0])
