"""Rule map_orbit_shard: the periodic orbit of every cell of one shard of the propensity map."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns
from squeal_delay.orbits.maps import map_orbit_cells
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.maps import orbit_shard_cells

with job(snakemake):
    s = snakemake.params.specs
    m = s["maps"]
    cells = orbit_shard_cells(m.map, s["shard"], m.shards)
    print(f"shard {s['shard']} of {m.shards}: {len(cells)} cells, every {m.shards}th row of the map")
    write_columns(snakemake.output[0], map_orbit_cells(m.map, s["mode"], m.contact, cells))
