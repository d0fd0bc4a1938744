"""Simulation of the delay equation in time (paper Sec. 4): the compiled engine, the scenarios, the maps.

- :mod:`~squeal_delay.simulation.engine`: the compiled single-run kernels (RK4 with Hermite or linear history,
  RK6 with quintic history).
- :mod:`~squeal_delay.simulation.batched`: the batched ensemble and summary kernels for maps.
- :mod:`~squeal_delay.simulation.simulate`: runs of Eq. (1): delay schedules, the pulse, contact separation.
- :mod:`~squeal_delay.simulation.studies`: the paper's studies (Sec. 4.1 Figs 12-14, 4.2 Figs 16-20).
- :mod:`~squeal_delay.simulation.maps`: propensity maps over (τ, kn) or (τ, N0), sharded.

May import: :mod:`squeal_delay.model`, :mod:`squeal_delay.stability`, :mod:`squeal_delay.signals` (the fitted
frequency of a run) and the base modules.
"""
