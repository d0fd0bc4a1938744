"""Rule amplitude_vs_preload: the limit-cycle amplitude against the preload N0 (paper Fig. 17)."""

import numpy as np

from squeal_delay.io import redirect_output, write_csv
from squeal_delay.model import ModeParameters
from squeal_delay.simulate import Excitation
from squeal_delay.simulations import AMPLITUDE_COLUMNS, amplitude_vs_preload

with redirect_output(snakemake.log[0]):
    sim = snakemake.params.sim
    c, pre = sim["contact"], sim["preload"]
    rows = amplitude_vs_preload(
        ModeParameters(**snakemake.params.mode),
        c["delay_s"],
        np.linspace(pre["start_N"], pre["stop_N"], pre["points"]),
        pre["duration_s"],
        pre["settle_s"],
        sim["dt_s"],
        Excitation(**sim["excitation"]),
        c["friction_coefficient"],
        c["modal_mass_kg"],
    )
    write_csv(snakemake.output[0], AMPLITUDE_COLUMNS, rows)
