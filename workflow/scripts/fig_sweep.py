"""Rules fig07-fig10: a sweep of tau* (or of the onset frequency) with its analytic boundaries."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.stability import plot_sweep
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    save_figure(plot_sweep(snakemake.input[0], snakemake.input[1], snakemake.params.kind), *snakemake.output)
