"""Rule coupled_map: a coupled map's amplitude and pitch over its cells, with the exact crossings over them."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.coupled import plot_coupled_map
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    i = snakemake.input
    save_figure(plot_coupled_map(i.table, i.curves, i.summary), *snakemake.output)
