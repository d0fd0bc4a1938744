"""Rule stability_chart: exact unstable-root counts over (delay, parameter), stored as .npy + JSON axes."""

import numpy as np

from squeal_delay.io import atomic_path, redirect_output, write_json
from squeal_delay.model import ModeParameters
from squeal_delay.sensitivity import chart_axes, stability_chart

with redirect_output(snakemake.log[0]):
    spec = snakemake.params.spec
    base = ModeParameters(**snakemake.params.mode)
    axes = chart_axes(**spec["sweep"], tau_max_s=spec["tau_max_s"], tau_points=spec["tau_points"])
    counts = stability_chart(base, axes).astype(np.int16)
    with atomic_path(snakemake.output.counts, suffix=".npy") as tmp:
        np.save(tmp, counts, allow_pickle=False)
    write_json(
        snakemake.output.axes,
        {
            "parameter": axes["parameter"],
            "rows": "parameter values (index 0 = first value)",
            "columns": "delays in s",
            "delay_s": {"start": 0.0, "stop": spec["tau_max_s"], "points": spec["tau_points"], "spacing": "linear"},
            "values": {k: spec["sweep"][k] for k in ("start", "stop", "points", "spacing")},
            "base_mode": snakemake.params.mode,
            "dtype": "int16",
            "max_count": int(counts.max()),
            "stable_fraction": float((counts == 0).mean()),
        },
    )
