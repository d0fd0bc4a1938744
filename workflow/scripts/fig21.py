"""Rule fig21: the measured (by default the stand-in) signal over time (paper Fig. 21)."""

from squeal_delay.io import redirect_output
from squeal_delay.plotting import plot_signal, save_figure
from squeal_delay.signals import read_signal

with redirect_output(snakemake.log[0]):
    signal = snakemake.params.specs["signal"]
    sig = read_signal(snakemake.input[0], signal.sampling_rate_hz, signal.column)
    save_figure(plot_signal(sig, signal.label), snakemake.output[0])
