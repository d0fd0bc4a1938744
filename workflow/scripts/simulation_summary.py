"""Rule simulation_summary: the verdicts the report states about the runs of Figs 12, 13, 16 and 17."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import pandas as pd

from squeal_delay.io import read_columns, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.studies import contact_run_summary, linear_run_summary, proportionality

with job(snakemake):
    s = snakemake.params.specs
    mode, sim = s["mode"], s["simulation"]
    linear = []
    for path, delay in zip(snakemake.input.linear, sim.linear.runs.values(), strict=True):
        run = read_columns(path)
        linear.append(linear_run_summary(run["t_s"], run["x_m"], float(delay), mode, sim.linear.fit_window_s))
    run = read_columns(snakemake.input.contact)
    contact = contact_run_summary(run["t_s"], run["x_m"], run["normal_force_N"], sim.preload.settle_s)
    table = pd.read_csv(snakemake.input.amplitudes)
    c = sim.contact.contact
    write_json(
        snakemake.output[0],
        {
            "linear_runs": linear,
            "contact_run": dict(contact, delay_s=sim.contact.delay_s, normal_force_N=c.normal_force_N),
            "amplitude_vs_preload": dict(
                proportionality(table["normal_force_N"], table["max_amplitude_m"]),
                all_bounded=bool(table["bounded"].all()),
            ),
            "assumptions": {
                "excitation": {
                    "amplitude_m_s2": sim.excitation.amplitude_m_s2,
                    "start_s": sim.excitation.start_s,
                    "width_s": sim.excitation.width_s,
                },
                "friction_coefficient": c.friction_coefficient,
                "modal_mass_kg": c.modal_mass_kg,
                "history": sim.history,
                "dt_s": sim.dt_s,
            },
        },
    )
