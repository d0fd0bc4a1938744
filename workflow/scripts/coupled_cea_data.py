"""Rule coupled_cea_data: the CEA picture of one model of the models sheet (its rightmost roots against the
friction coefficient at tau = 0 and at the sheet's delays), its flutter boundary and flutter pair."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.coupled_models import cea_picture

with job(snakemake):
    s = snakemake.params.specs
    c = s["coupled"]
    table, summary = cea_picture(s["sheet_model"], c.cea_friction_points, c.cea_delay_friction_points, c.cea_roots)
    write_columns(snakemake.output.table, table)
    write_json(snakemake.output.summary, summary)
    print(f"flutter without delay at mu* = {summary['flutter_coefficient']}")
