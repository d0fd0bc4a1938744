"""Stability of the equilibrium (paper Sec. 2.2, 3): exact crossings, the independent spectral check, sensitivity.

- :mod:`~squeal_delay.stability.direct`: Olgac and Sipahi's direct method (Sec. 2.2, 3.1): crossings, root
  tendency, Table 1, the minimum destabilizing delay, vectorized forms and the exact charts.
- :mod:`~squeal_delay.stability.spectrum`: the rightmost roots by Chebyshev collocation and Newton's method, the
  independent check of the direct method.
- :mod:`~squeal_delay.stability.checks`: the direct method's counts against the spectral ones.
- :mod:`~squeal_delay.stability.sensitivity`: Sec. 3.2-3.4 (Figs 7-10, 14): τ* over one parameter, the charts.
- :mod:`~squeal_delay.stability.tables`: the rows of Table 1 and of the roots, as published columns.
- :mod:`~squeal_delay.stability.modesheet`: a brake's modes from a sheet, each analysed and ranked.

May import: :mod:`squeal_delay.model` and the base modules (errors, io, progress, sheets, schemas).
"""
