"""Rule fig16: the bounded response with contact separation and the net normal force (paper Fig. 16)."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting import plot_contact_run, save_figure

with redirect_output(snakemake.log[0]):
    save_figure(plot_contact_run(snakemake.input[0], snakemake.params.contact), snakemake.output[0])
