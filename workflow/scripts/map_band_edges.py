"""Rule map_band_edges: the exact edge of every bounded band over the map's k_n axis."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.orbits.bands import AXIS_EDGE_COLUMNS, band_edges_over_coupling
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.maps import map_axes

with job(snakemake):
    s = snakemake.params.specs
    spec, mode = s["maps"].map, s["mode"]
    values, _ = map_axes(spec)
    couplings = values if spec.parameter == "coupling" else [mode.coupling_per_s2]  # N0 does not move an edge
    rows = band_edges_over_coupling(mode, s["maps"].contact, couplings, spec.tau_min_s, spec.tau_max_s, print)
    write_csv(snakemake.output[0], AXIS_EDGE_COLUMNS, rows)
