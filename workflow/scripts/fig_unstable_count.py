"""Rule fig_unstable_count: unstable-root count over the delay, direct method against the spectral check."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting.stability import plot_unstable_count
from squeal_delay.plotting.style import save_figure

with redirect_output(snakemake.log[0]):
    fig = plot_unstable_count(snakemake.input.scan, snakemake.input.table)
    save_figure(fig, *snakemake.output)
