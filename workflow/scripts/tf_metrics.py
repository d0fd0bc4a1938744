"""Rules tf_metrics_simulation, tf_metrics_signal: the time-frequency metrics of one signal (Sec. 5)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.signals.events import tf_metrics
from squeal_delay.signals.measured import read_signal

with job(snakemake):
    s = snakemake.params.specs
    tf, signal = s["timefreq"], s["signal"]
    path = snakemake.input[0]
    if signal is None:  # the simulated run: its acceleration, at the run's own rate
        sig = read_signal(path, None, "a_m_s2", min_duration_s=2 * tf.metrics_window_s)
    else:
        sig = signal.read(min_duration_s=2 * tf.metrics_window_s)
    m = tf_metrics(sig.values, sig.sampling_rate_hz, window_s=tf.metrics_window_s)
    write_json(
        snakemake.output[0], dict(m.as_dict(), details=m.details, sampling_rate_hz=sig.sampling_rate_hz, source=path)
    )
