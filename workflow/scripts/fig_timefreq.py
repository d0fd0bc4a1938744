"""Rules fig22, fig23: spectrogram with its ridge, and the instantaneous frequency around the bounding time."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import json
from pathlib import Path

from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.signals import plot_timefreq
from squeal_delay.plotting.style import save_figure
from squeal_delay.signals.measured import read_signal
from squeal_delay.signals.timefreq import timefreq_view

with job(snakemake):
    s = snakemake.params.specs
    tf, signal = s["timefreq"], s["signal"]
    if signal is None:  # the simulated run
        sig = read_signal(snakemake.input.signal, None, "a_m_s2")
    else:
        sig = signal.read()
    metrics = json.loads(Path(snakemake.input.metrics).read_text())
    view = timefreq_view(sig.values, sig.sampling_rate_hz, metrics, tf.window_s, tf.hop_s, tf.detail_halfwidth_s)
    save_figure(plot_timefreq(view, metrics, s["label"]), *snakemake.output)
