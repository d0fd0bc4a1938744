"""Rule coupled_map_shard: the contact-separation runs of one shard of a coupled map, in one compiled call."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import read_columns, write_columns
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.coupled_maps import simulate_coupled_plan

with job(snakemake):
    s = snakemake.params.specs
    plan = read_columns(snakemake.input.plan)
    mine = plan["shard"] == s["shard"]
    part = {k: v[mine] for k, v in plan.items()}
    columns = simulate_coupled_plan(s["sheet_model"], s["coupled"].maps, s["kind"], part, threads=snakemake.threads)
    write_columns(snakemake.output[0], columns)
    run_s = columns["t_end_s"][columns["max_duration_s"] > 0].sum()
    print(f"shard {s['shard']}: {mine.sum()} cells, {run_s:.6g} s run")
