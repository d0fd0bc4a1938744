"""Rules fig12, fig13: displacement over time of linear runs."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting import plot_runs, save_figure

with redirect_output(snakemake.log[0]):
    save_figure(plot_runs(list(snakemake.input), snakemake.params.title), *snakemake.output)
