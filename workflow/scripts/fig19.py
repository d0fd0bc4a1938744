"""Rule fig19: the delay over time, falling through the threshold (and the reverse case) (paper Fig. 19)."""

from squeal_delay.io import redirect_output
from squeal_delay.model import ModeParameters
from squeal_delay.plotting import plot_delay_schedules, save_figure
from squeal_delay.stability import minimum_destabilizing_delay

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    threshold = minimum_destabilizing_delay(ModeParameters(**p.mode))
    save_figure(plot_delay_schedules(p.falling, p.rising, threshold), snakemake.output[0])
