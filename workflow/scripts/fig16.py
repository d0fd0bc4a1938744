"""Rule fig16: the bounded response with contact separation and the net normal force (paper Fig. 16)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_contact_run
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    run = snakemake.params.specs["simulation"].contact
    save_figure(plot_contact_run(snakemake.input[0], run.delay_s, run.contact), *snakemake.output)
