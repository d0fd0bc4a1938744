"""Rule fig14: frequency and growth rate of the rightmost root over the delay (paper Fig. 14)."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting.stability import plot_onset_frequency
from squeal_delay.plotting.style import save_figure

with redirect_output(snakemake.log[0]):
    save_figure(plot_onset_frequency(*snakemake.input), *snakemake.output)
