"""Rule map_orbits: join the orbit shards, and set the orbits and the exact band edges beside the simulations."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import read_columns, write_columns, write_json
from squeal_delay.orbits.bands import read_axis_edges
from squeal_delay.orbits.maps import band_edges_vs_map, orbit_map_summary
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.maps import gather_shards

with job(snakemake):
    i, o = snakemake.input, snakemake.output
    orbits = gather_shards(list(i.shards))
    sim = read_columns(i.map)
    write_columns(o.table, orbits)
    write_json(o.summary, orbit_map_summary(sim, orbits))
    if snakemake.params.parameter == "coupling":
        write_json(o.edges, band_edges_vs_map(read_axis_edges(i.edges), sim))
    else:
        write_json(o.edges, {"note": "a preload map: the edges do not depend on N0 (one row, at the mode's k_n)"})
