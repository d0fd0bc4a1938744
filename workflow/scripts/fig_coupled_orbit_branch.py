"""Rule coupled_orbit_branch: a coupled model's branches of limit cycles over the delay (amplitude per degree of
freedom and frequency), with their band edges, births and stability."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.coupled import plot_coupled_orbit_branch
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    i = snakemake.input
    save_figure(plot_coupled_orbit_branch(i.table, i.summary), *snakemake.output)
