"""Rules simulate_disappearance, simulate_delay_rising: a run with a ramped delay and contact separation."""

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.simulate import simulate

with redirect_output(snakemake.log[0]):
    s = snakemake.params.specs
    sc, sim = s["scenario"], s["simulation"]
    result = simulate(s["mode"], sc.schedule, sc.duration_s, sim.dt_s, sim.history, sc.excitation, sim.contact.contact)
    if result.overflow_index is not None:  # never write NaN or inf as a result
        raise ValueError(
            f"the response grew past the floating-point range at t = {result.t_s[result.overflow_index]:.6g} s: "
            "the mode is unstable at this delay for this long; shorten the run or change the delay"
        )
    columns = result.columns()
    columns["delay_s"] = sc.schedule.at(result.t_s)
    write_columns(snakemake.output[0], columns)
