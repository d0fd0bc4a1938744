"""Rule sweep: tau* and the onset frequency over one parameter (paper Sec. 3.2-3.4, Figs 7-10)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.sensitivity import write_sweep

with job(snakemake):
    s = snakemake.params.specs
    summary = write_sweep(s["sweep"], s["mode"], snakemake.output.csv, snakemake.output.json)
    print(summary["trend"]["breaks"], summary["trend"]["violations"])
