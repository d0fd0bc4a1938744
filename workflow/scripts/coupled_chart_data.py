"""Rule coupled_chart_data: the exact (mu, tau) chart of one model of the models sheet."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.coupled_charts import write_friction_chart
from squeal_delay.stability.coupled_models import chart_for_model, chart_summary

with job(snakemake):
    s = snakemake.params.specs
    c, item = s["coupled"], s["sheet_model"]
    chart = chart_for_model(item, c.chart_friction_points, c.chart_delay_points)
    o = snakemake.output
    summary = chart_summary(item, c.chart_friction_points, c.chart_delay_points)
    write_friction_chart(chart, o.counts, o.curves, o.summary, summary)
