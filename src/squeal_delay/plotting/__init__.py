"""The figures: views that draw result data and compute nothing a rule should.

- :mod:`~squeal_delay.plotting.style`: one figure style, and saving that gives the same bytes twice.
- :mod:`~squeal_delay.plotting.stability`, :mod:`~squeal_delay.plotting.simulation`,
  :mod:`~squeal_delay.plotting.signals`, :mod:`~squeal_delay.plotting.orbits`: the figures of each stage.

May import: the science subpackages (for their result types) and the base modules.
"""
