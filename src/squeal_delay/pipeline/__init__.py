"""The pipeline's side of the library: from the config to the report. No science is done here.

- :mod:`~squeal_delay.pipeline.specs`: the config validated against its schema and turned into typed specs once.
- :mod:`~squeal_delay.pipeline.layout`: where every result lives under ``results/``.
- :mod:`~squeal_delay.pipeline.jobs`: a rule script's job: its log, and the record of the values of each output.
- :mod:`~squeal_delay.pipeline.warm`: warm workers, in which a rule script's job starts with its imports made.
- :mod:`~squeal_delay.pipeline.kernel`: the notebooks' Jupyter kernel, started in a warm worker.
- :mod:`~squeal_delay.pipeline.captions`: the figures' captions, one source for both reports.
- :mod:`~squeal_delay.pipeline.paper`: Table 1 as printed, and the comparison with it.
- :mod:`~squeal_delay.pipeline.scorecard`: the paper's claims decided from the results.
- :mod:`~squeal_delay.pipeline.notebooks`: deterministic notebooks and the one-page report.
- :mod:`~squeal_delay.pipeline.integrity`: damaged outputs recognised, so that they are rebuilt.

May import: every science subpackage and the base modules; nothing below imports it.
"""
