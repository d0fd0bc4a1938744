"""Rule map_shard: the contact-separation runs of one shard of the propensity map, in one compiled call."""

import numba

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.maps import map_cells, map_spec_from_config, shard_range
from squeal_delay.model import ModeParameters
from squeal_delay.simulate import ContactSeparation, Excitation

with redirect_output(snakemake.log[0]):
    numba.set_num_threads(max(1, min(snakemake.threads, numba.config.NUMBA_NUM_THREADS)))
    p = snakemake.params
    spec = map_spec_from_config(p.maps, p.sim["dt_s"])
    c = p.sim["contact"]
    contact = ContactSeparation(c["normal_force_N"], c["friction_coefficient"], c["modal_mass_kg"])
    cells = shard_range(spec, p.shard, p.maps["shards"])
    columns = map_cells(spec, ModeParameters(**p.mode), contact, Excitation(**p.sim["excitation"]), cells)
    write_columns(snakemake.output[0], columns)
    print(f"shard {p.shard}: cells {cells.start}..{cells.stop - 1}")
