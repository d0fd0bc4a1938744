"""Rule fig_unstable_count: unstable-root count over the delay, direct method against the spectral check."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.stability import plot_unstable_count
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    fig = plot_unstable_count(snakemake.input.scan, snakemake.input.table)
    save_figure(fig, *snakemake.output)
