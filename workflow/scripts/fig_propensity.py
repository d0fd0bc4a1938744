"""Rule propensity: the modes ranked by their minimum destabilizing delay, with their onset frequencies."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.stability import plot_propensity
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_propensity(snakemake.input[0]), *snakemake.output)
