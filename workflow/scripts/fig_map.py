"""Rules map_amplitude, map_frequency: a propensity map with the exact stability boundaries drawn over it."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_map
from squeal_delay.plotting.style import save_figure
from squeal_delay.simulation.maps import map_crossing_curves

with job(snakemake):
    s = snakemake.params.specs
    spec = s["maps"].map
    curves = map_crossing_curves(spec, s["mode"])
    fig = plot_map(snakemake.input[0], s["quantity"], spec.parameter, spec.spacing, s["mode"].coupling_per_s2, curves)
    save_figure(fig, *snakemake.output)
