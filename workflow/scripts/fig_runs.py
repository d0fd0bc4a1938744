"""Rules fig12, fig13: displacement over time of linear runs."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting.simulation import plot_runs
from squeal_delay.plotting.style import save_figure

with redirect_output(snakemake.log[0]):
    save_figure(plot_runs(list(snakemake.input), snakemake.params.title), *snakemake.output)
