"""Rule map_plan: every cell's exact counts, growth rate and run length, and its shard (dealt by run length)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.maps import map_plan

with job(snakemake):
    s = snakemake.params.specs
    jobs = s["maps"]
    plan = map_plan(jobs.map, s["mode"], jobs.contact, jobs.excitation, jobs.shards)
    write_columns(snakemake.output[0], plan)
    for shard in range(jobs.shards):
        mine = plan["shard"] == shard
        print(f"shard {shard}: {mine.sum()} cells, {plan['max_duration_s'][mine].sum():.6g} s of runs at most")
