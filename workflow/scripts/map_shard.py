"""Rule map_shard: the contact-separation runs of one shard of the propensity map, in one compiled call."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import numba

from squeal_delay.io import read_columns, write_columns
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.maps import simulate_plan

with job(snakemake):
    numba.set_num_threads(max(1, min(snakemake.threads, numba.config.NUMBA_NUM_THREADS)))
    s = snakemake.params.specs
    jobs = s["maps"]
    plan = read_columns(snakemake.input[0])
    mine = plan["shard"] == s["shard"]
    columns = simulate_plan(jobs.map, s["mode"], jobs.contact, jobs.excitation, {k: v[mine] for k, v in plan.items()})
    write_columns(snakemake.output[0], columns)
    print(
        f"shard {s['shard']}: {mine.sum()} cells, {columns['t_end_s'][columns['max_duration_s'] > 0].sum():.6g} s run"
    )
