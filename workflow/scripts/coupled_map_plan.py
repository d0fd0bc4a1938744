"""Rule coupled_map_plan: a coupled map's cells (exact counts, growth rates, run lengths, shards) and crossings."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns, write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.coupled_maps import CROSSING_COLUMNS, coupled_map_plan

with job(snakemake):
    s = snakemake.params.specs
    spec, item, kind = s["coupled"].maps, s["sheet_model"], s["kind"]
    plan, curves = coupled_map_plan(item, spec, kind, spec.shards)
    write_columns(snakemake.output.plan, plan)
    write_csv(snakemake.output.curves, CROSSING_COLUMNS, [dict(zip(CROSSING_COLUMNS, p)) for p in curves])
    for shard in range(spec.shards):
        mine = plan["shard"] == shard
        print(f"shard {shard}: {mine.sum()} cells, {plan['max_duration_s'][mine].sum():.6g} s of runs at most")
