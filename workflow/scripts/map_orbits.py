"""Rule map_orbits: join the orbit shards, and set the orbits beside the simulations cell by cell."""

from squeal_delay.io import read_columns, redirect_output, write_columns, write_json
from squeal_delay.maps import gather_shards, orbit_map_summary

with redirect_output(snakemake.log[0]):
    orbits = gather_shards(list(snakemake.input.shards))
    write_columns(snakemake.output.table, orbits)
    write_json(snakemake.output.summary, orbit_map_summary(read_columns(snakemake.input.map), orbits))
