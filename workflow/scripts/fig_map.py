"""Rules map_amplitude, map_frequency: a propensity map with the exact stability boundaries drawn over it."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting import plot_map, save_figure

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    save_figure(plot_map(snakemake.input[0], p.quantity, p.mode, p.maps), snakemake.output[0])
