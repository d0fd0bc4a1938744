"""Rule fig_map_orbits: the propensity map's cells by what the orbit computation and the simulation say."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.orbits import plot_map_orbits
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    spec = snakemake.params.specs["maps"].map
    save_figure(
        plot_map_orbits(snakemake.input.map, snakemake.input.orbits, spec.parameter, spec.spacing), *snakemake.output
    )
