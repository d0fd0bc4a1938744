"""Rule fig21: the measured (by default the stand-in) signal over time (paper Fig. 21)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.signals import plot_signal
from squeal_delay.plotting.style import save_figure

with job(snakemake):
    signal = snakemake.params.specs["signal"]
    sig = signal.read()
    save_figure(plot_signal(sig, signal.label), *snakemake.output)
