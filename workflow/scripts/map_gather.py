"""Rule map_gather: join the shards (ordered by cell) into one map, and summarize it."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.maps import gather_shards, map_summary

with job(snakemake):
    columns = gather_shards(list(snakemake.input))
    write_columns(snakemake.output.table, columns)
    write_json(snakemake.output.summary, map_summary(columns))
