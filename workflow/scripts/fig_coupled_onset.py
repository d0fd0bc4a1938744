"""Rule coupled_onset: the unstable modes of one coupled model, at the delay margin and at the flutter boundary."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.coupled import plot_onset_mode
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_onset_mode(snakemake.input.stability, snakemake.input.cea), *snakemake.output)
