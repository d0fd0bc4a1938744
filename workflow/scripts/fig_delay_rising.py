"""Rule fig_delay_rising: the reverse case, the delay rising through the threshold and squeal starting."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_delay_rising
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_delay_rising(snakemake.input[0]), *snakemake.output)
