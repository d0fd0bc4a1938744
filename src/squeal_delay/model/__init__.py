"""The model: the equation of motion and its characteristic function.

- :mod:`squeal_delay.model.mode`: one mode, the paper's Eq. (1), (2), (4) (mode parameters, the characteristic
  function and its derivatives, the root velocity ds/dτ).

May import: :mod:`squeal_delay.errors` only.
"""
