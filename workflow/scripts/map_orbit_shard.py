"""Rule map_orbit_shard: the periodic orbit of every cell of one shard of the propensity map."""

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.orbits.maps import map_orbit_cells
from squeal_delay.simulation.maps import orbit_shard_cells

with redirect_output(snakemake.log[0]):
    s = snakemake.params.specs
    m = s["maps"]
    cells = orbit_shard_cells(m.map, s["shard"], m.shards)
    print(f"shard {s['shard']} of {m.shards}: {len(cells)} cells, every {m.shards}th row of the map")
    write_columns(snakemake.output[0], map_orbit_cells(m.map, s["mode"], m.contact, cells))
