"""squeal-delay: a friction-squeal model with a time delay (Chen et al., J. Sound Vib. 311 (2008) 516-536).

The modules follow the paper's sections:

- :mod:`squeal_delay.model`      Eq. (1), (2), (4): mode parameters and the characteristic function
- :mod:`squeal_delay.stability`  Sec. 2.2 and 3.1: Olgac's direct method, Table 1
- :mod:`squeal_delay.spectrum`   the independent check: collocation eigenvalues + Newton refinement
- :mod:`squeal_delay.paper`      Table 1 and the (omega, T) pairs as printed, and the comparison with them
"""

from squeal_delay.model import PAPER_MODE, ModeParameters

__all__ = ["PAPER_MODE", "ModeParameters", "__version__"]
__version__ = "0.1.0"
