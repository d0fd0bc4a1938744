"""Rule simulation_summary: the verdicts the report states about the runs of Figs 12, 13, 16 and 17."""

import pandas as pd

from squeal_delay.io import read_columns, redirect_output, write_json
from squeal_delay.model import ModeParameters
from squeal_delay.simulations import contact_run_summary, linear_run_summary, proportionality

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    mode = ModeParameters(**p.mode)
    delays = p.sim["linear"]["unstable_delays_s"] + p.sim["linear"]["stable_delays_s"]
    linear = []
    for path, delay in zip(snakemake.input.linear, delays):
        run = read_columns(path)
        linear.append(linear_run_summary(run["t_s"], run["x_m"], float(delay), mode, p.sim["linear"]["fit_window_s"]))
    run = read_columns(snakemake.input.contact)
    contact = contact_run_summary(run["t_s"], run["x_m"], run["normal_force_N"], p.sim["preload"]["settle_s"])
    table = pd.read_csv(snakemake.input.amplitudes)
    write_json(
        snakemake.output[0],
        {
            "linear_runs": linear,
            "contact_run": dict(
                contact, delay_s=p.sim["contact"]["delay_s"], normal_force_N=p.sim["contact"]["normal_force_N"]
            ),
            "amplitude_vs_preload": dict(
                proportionality(table["normal_force_N"], table["max_amplitude_m"]),
                all_bounded=bool(table["bounded"].all()),
            ),
            "assumptions": {
                "excitation": p.sim["excitation"],
                "friction_coefficient": p.sim["contact"]["friction_coefficient"],
                "modal_mass_kg": p.sim["contact"]["modal_mass_kg"],
                "history": p.sim["history"],
                "dt_s": p.sim["dt_s"],
            },
        },
    )
