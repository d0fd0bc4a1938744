"""Rules simulate_linear, simulate_contact: one run of Eq. (1) stored as Parquet (t_s, x_m, v_m_s, a_m_s2[, N])."""

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.model import ModeParameters
from squeal_delay.simulate import ContactSeparation, Excitation, simulate

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    sim = p.sim
    contact = None
    if p.contact is not None:
        contact = ContactSeparation(
            float(snakemake.wildcards.force), p.contact["friction_coefficient"], p.contact["modal_mass_kg"]
        )
    result = simulate(
        ModeParameters(**p.mode),
        float(snakemake.wildcards.delay),
        p.duration_s,
        sim["dt_s"],
        sim["history"],
        Excitation(**sim["excitation"]),
        contact,
    )
    write_columns(snakemake.output[0], result.columns())
    print(f"{result.settings['steps']} steps, max |x| = {abs(result.x_m).max():.6g} m")
