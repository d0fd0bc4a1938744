"""Rule map_shard: the contact-separation runs of one shard of the propensity map, in one compiled call."""

import numba

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.maps import map_cells, shard_range

with redirect_output(snakemake.log[0]):
    numba.set_num_threads(max(1, min(snakemake.threads, numba.config.NUMBA_NUM_THREADS)))
    s = snakemake.params.specs
    jobs = s["maps"]
    cells = shard_range(jobs.map, s["shard"], jobs.shards)
    columns = map_cells(jobs.map, s["mode"], jobs.contact, jobs.excitation, cells)
    write_columns(snakemake.output[0], columns)
    print(f"shard {s['shard']}: cells {cells.start}..{cells.stop - 1}")
