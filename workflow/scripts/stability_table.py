"""Rule stability_table: the paper's Table 1 (Sec. 3.1) for the configured mode, by the direct method."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv, write_json, write_text
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.direct import analyse
from squeal_delay.stability.tables import STABILITY_COLUMNS, stability_markdown, stability_rows, stability_summary

with job(snakemake):
    s = snakemake.params.specs
    analysis = analyse(s["mode"], s["stability"].tau_max_s)
    write_csv(snakemake.output.csv, STABILITY_COLUMNS, stability_rows(analysis))
    write_text(snakemake.output.md, stability_markdown(analysis))
    write_json(snakemake.output.json, stability_summary(analysis))
    print(f"{len(analysis.crossings)} crossings up to {analysis.tau_max_s} s; regime {analysis.regime}")
