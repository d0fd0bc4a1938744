"""Rule coupled_map_gather: a coupled map's shards joined, and what it shows (the stable cells' decay check)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns, write_json
from squeal_delay.pipeline.jobs import job, made_with
from squeal_delay.simulation.coupled_maps import coupled_map_summary
from squeal_delay.simulation.maps import gather_shards

with job(snakemake):
    s = snakemake.params.specs
    item, kind = s["sheet_model"], s["kind"]
    columns = gather_shards(snakemake.input.shards)
    meta = made_with(snakemake.rule, dict(snakemake.wildcards.items()), s)
    write_columns(snakemake.output.table, columns, metadata=meta)
    summary = coupled_map_summary(item, s["coupled"].maps, kind, columns)
    write_json(snakemake.output.summary, summary)
    print(f"{item.name} {kind} map: {summary['status_of_unstable']}; stable checks decay: "
          f"{summary['stable_checks_all_decay']}")  # fmt: skip
