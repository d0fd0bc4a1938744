"""Rule fig20: acceleration of the disappearance run, and its envelope against the frozen-delay prediction."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_disappearance
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    i = snakemake.input
    save_figure(plot_disappearance(i.run, i.envelopes, i.summary), *snakemake.output)
