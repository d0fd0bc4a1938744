"""Rule fig_map_orbits: the propensity map's cells by what the orbit computation and the simulation say."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting.orbits import plot_map_orbits
from squeal_delay.plotting.style import save_figure

with redirect_output(snakemake.log[0]):
    spec = snakemake.params.specs["maps"].map
    save_figure(
        plot_map_orbits(snakemake.input.map, snakemake.input.orbits, spec.parameter, spec.spacing), *snakemake.output
    )
