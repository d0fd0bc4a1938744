"""squeal-delay: a friction-squeal model with a time delay (Chen et al., J. Sound Vib. 311 (2008) 516-536).

The subpackages follow the stages of the work and the paper's sections (docs/architecture.md draws the house):

- :mod:`squeal_delay.model`       Eq. (1), (2), (4): the mode and its characteristic function
- :mod:`squeal_delay.stability`   Sec. 2.2-3.4: Olgac's direct method, Table 1, the spectral check, sensitivity
- :mod:`squeal_delay.simulation`  Sec. 4: the compiled engine, the paper's runs, propensity maps
- :mod:`squeal_delay.orbits`      beyond the paper: limit cycles as periodic orbits
- :mod:`squeal_delay.signals`     Sec. 5: signal files, squeal events, time-frequency metrics
- :mod:`squeal_delay.campaign`    many recordings matched to the predicted modes
- :mod:`squeal_delay.pipeline`    the config as typed specs, the results layout, the scorecard and the report
- :mod:`squeal_delay.plotting`    the figures
- :mod:`squeal_delay.cli`         the ``squeal-delay`` command

and the base modules every stage may use: :mod:`~squeal_delay.errors`, :mod:`~squeal_delay.io`,
:mod:`~squeal_delay.progress`, :mod:`~squeal_delay.sheets`, :mod:`~squeal_delay.schemas`.
"""

__all__ = ["PAPER_MODE", "ModeParameters", "__version__"]
__version__ = "0.1.0"


def __getattr__(name):
    """``PAPER_MODE`` and ``ModeParameters`` from :mod:`squeal_delay.model.mode`, imported when first asked for:
    importing the package alone (a rule script's :func:`~squeal_delay.pipeline.warm.hand_over`) needs no NumPy."""
    if name in ("PAPER_MODE", "ModeParameters"):
        from squeal_delay.model import mode

        return getattr(mode, name)
    raise AttributeError(f"module 'squeal_delay' has no attribute {name!r}")
