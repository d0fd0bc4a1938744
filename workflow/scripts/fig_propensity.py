"""Rule propensity: the modes ranked by their minimum destabilizing delay, with their onset frequencies."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting.stability import plot_propensity
from squeal_delay.plotting.style import save_figure

with redirect_output(snakemake.log[0]):
    save_figure(plot_propensity(snakemake.input[0]), *snakemake.output)
