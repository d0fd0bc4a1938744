"""Rules stability_chart, mode_chart_data: exact unstable-root counts over (delay, parameter) with the crossing
curves, stored as .npy (counts), JSON (axes) and Parquet (curves)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.sensitivity import chart_for_mode, chart_from_spec, write_chart

with job(snakemake):
    s = snakemake.params.specs
    if "chart" in s:  # the configured mode's charts
        chart = chart_from_spec(s["mode"], s["chart"])
    else:  # one mode of the mode sheet
        chart = chart_for_mode(s["sheet_mode"], s["mode_sheet"])
    o = snakemake.output
    write_chart(chart, o.counts, o.axes, o.curves)
