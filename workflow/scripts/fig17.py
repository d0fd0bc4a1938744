"""Rule fig17: the limit-cycle amplitude against the preload (paper Fig. 17)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_amplitude_vs_preload
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    delay_s = snakemake.params.specs["simulation"].contact.delay_s
    save_figure(plot_amplitude_vs_preload(snakemake.input[0], delay_s), *snakemake.output)
