"""Rules fig_orbit_delay, fig_orbit_coupling: the branches of periodic orbits with the describing function and
long simulations."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.orbits import plot_orbit_branch
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    i = snakemake.input
    save_figure(plot_orbit_branch(i.table, i.meta, i.checks, snakemake.params.parameter), *snakemake.output)
