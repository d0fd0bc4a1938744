"""Rules fig22, fig23: spectrogram with its ridge, and the instantaneous frequency around the bounding time."""

import json
from pathlib import Path

from squeal_delay.io import read_columns, redirect_output
from squeal_delay.plotting import plot_timefreq, save_figure
from squeal_delay.signals import read_signal

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    path = snakemake.input.signal
    if path.endswith(".parquet"):
        run = read_columns(path)
        values, rate = run[p.column], 1.0 / float(run["t_s"][1] - run["t_s"][0])
    else:
        sig = read_signal(path, p.sampling_rate_hz, p.column)
        values, rate = sig.values, sig.sampling_rate_hz
    metrics = json.loads(Path(snakemake.input.metrics).read_text())
    fig = plot_timefreq(values, rate, metrics, p.tf["window_s"], p.tf["hop_s"], p.tf["detail_halfwidth_s"], p.label)
    save_figure(fig, snakemake.output[0])
