"""Rules simulate_linear, simulate_contact: one run of Eq. (1) stored as Parquet (t_s, x_m, v_m_s, a_m_s2[, N])."""

from dataclasses import replace

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.simulate import simulate

with redirect_output(snakemake.log[0]):
    s = snakemake.params.specs
    sim = s["simulation"]
    delay = float(snakemake.wildcards.delay)
    if s["separation"]:
        contact = replace(sim.contact.contact, normal_force_N=float(snakemake.wildcards.force))
        duration = sim.contact.duration_s
    else:
        contact, duration = None, sim.linear.duration_s
    result = simulate(s["mode"], delay, duration, sim.dt_s, sim.history, sim.excitation, contact)
    result.require_finite()  # never write NaN or inf as a result
    write_columns(snakemake.output[0], result.columns())
    print(f"{result.settings['steps']} steps, max |x| = {abs(result.x_m).max():.6g} m")
