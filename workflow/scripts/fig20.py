"""Rule fig20: acceleration of the disappearance run, and its envelope against the frozen-delay prediction."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting.simulation import plot_disappearance
from squeal_delay.plotting.style import save_figure

with redirect_output(snakemake.log[0]):
    i = snakemake.input
    save_figure(plot_disappearance(i.run, i.envelopes, i.summary), *snakemake.output)
