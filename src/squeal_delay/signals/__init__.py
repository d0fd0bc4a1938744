"""Measured and simulated signals (paper Sec. 5): reading them, finding squeal events, time-frequency metrics.

- :mod:`~squeal_delay.signals.readers`: the file formats (TDMS, MDF4, WAV/FLAC, UFF58, CSV/TSV, Parquet, NPY).
- :mod:`~squeal_delay.signals.measured`: a measured signal read and checked; the stand-in burst.
- :mod:`~squeal_delay.signals.timefreq`: spectrograms, ridges, instantaneous frequency, the metrics.
- :mod:`~squeal_delay.signals.events`: squeal events in a recording and their metrics.

May import: the base modules only.
"""
