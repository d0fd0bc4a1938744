"""Rule coupled_stability: the exact crossing table and stability facts of one model of the models sheet, at its
own friction coefficient."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.coupled import CROSSING_COLUMNS, analyse_coupled, crossing_rows, stability_summary

with job(snakemake):
    item = snakemake.params.specs["sheet_model"]
    result = analyse_coupled(item.file.model, item.tau_max_s)
    write_csv(snakemake.output[0], CROSSING_COLUMNS, crossing_rows(result))
    write_json(snakemake.output[1], stability_summary(result))
    print(f"{len(result.crossings)} crossings up to {item.tau_max_s} s; delay margin {result.delay_margin_s} s")
