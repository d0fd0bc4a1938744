"""Rule fig14: frequency and growth rate of the rightmost root over the delay (paper Fig. 14)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.stability import plot_onset_frequency
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_onset_frequency(*snakemake.input), *snakemake.output)
