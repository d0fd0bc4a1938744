"""Rules fig22, fig23: spectrogram with its ridge, and the instantaneous frequency around the bounding time."""

import json
from pathlib import Path

from squeal_delay.io import redirect_output
from squeal_delay.plotting import plot_timefreq, save_figure
from squeal_delay.signals import read_signal

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    sig = read_signal(snakemake.input.signal, p.sampling_rate_hz, p.column)
    metrics = json.loads(Path(snakemake.input.metrics).read_text())
    fig = plot_timefreq(
        sig.values, sig.sampling_rate_hz, metrics, p.tf["window_s"], p.tf["hop_s"], p.tf["detail_halfwidth_s"], p.label
    )
    save_figure(fig, snakemake.output[0])
