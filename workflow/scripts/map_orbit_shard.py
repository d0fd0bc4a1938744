"""Rule map_orbit_shard: the periodic orbit of every cell of one shard of the propensity map."""

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.maps import map_orbit_cells, shard_range

with redirect_output(snakemake.log[0]):
    s = snakemake.params.specs
    m = s["maps"]
    cells = shard_range(m.map, s["shard"], m.shards)
    print(f"shard {s['shard']}: cells {cells.start}..{cells.stop - 1}")
    write_columns(snakemake.output[0], map_orbit_cells(m.map, s["mode"], m.contact, cells))
