"""Rule sim_vs_roots: simulated frequency (PSD peak, fit) of linear runs beside the rightmost root (Sec. 4.1)."""

import numpy as np

from squeal_delay.io import redirect_output, write_csv
from squeal_delay.model import ModeParameters
from squeal_delay.simulate import Excitation
from squeal_delay.simulations import SIM_VS_ROOTS_COLUMNS, sim_vs_roots

with redirect_output(snakemake.log[0]):
    sim = snakemake.params.sim
    lin = sim["linear"]
    d = lin["table_delays_s"]
    rows = sim_vs_roots(
        ModeParameters(**snakemake.params.mode),
        np.linspace(d["start"], d["stop"], d["points"]),
        lin["table_duration_s"],
        lin["fit_window_s"],
        sim["dt_s"],
        Excitation(**sim["excitation"]),
    )
    write_csv(snakemake.output[0], SIM_VS_ROOTS_COLUMNS, rows)
