"""Rule fig19: the delay over time, falling through the threshold (and the reverse case) (paper Fig. 19)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import numpy as np

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.simulation import plot_delay_schedules
from squeal_delay.plotting.style import save_figure
from squeal_delay.stability.direct import minimum_destabilizing_delay

with job(snakemake):
    s = snakemake.params.specs
    d = s["disappearance"]
    curves = []
    for sc in (d.falling, d.rising):
        t = np.linspace(0.0, sc.duration_s, 801)
        curves.append((t, sc.schedule.at(t)))
    fig = plot_delay_schedules(curves[0], curves[1], minimum_destabilizing_delay(s["mode"]))
    save_figure(fig, *snakemake.output)
