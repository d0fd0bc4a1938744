"""Rules simulate_disappearance, simulate_delay_rising: a run with a ramped delay and contact separation."""

from squeal_delay.io import redirect_output, write_columns
from squeal_delay.model import ModeParameters
from squeal_delay.simulate import ContactSeparation, Excitation, simulate
from squeal_delay.simulations import ramp_schedule

with redirect_output(snakemake.log[0]):
    p = snakemake.params
    sc, sim, c = p.scenario, p.sim, p.sim["contact"]
    schedule = ramp_schedule(sc["tau_initial_s"], sc["ramp_start_s"], sc["ramp_rate_s_per_s"], sc["tau_final_s"])
    excitation = Excitation(**dict(sim["excitation"], start_s=sc["excitation_start_s"]))
    contact = ContactSeparation(c["normal_force_N"], c["friction_coefficient"], c["modal_mass_kg"])
    result = simulate(
        ModeParameters(**p.mode), schedule, sc["duration_s"], sim["dt_s"], sim["history"], excitation, contact
    )
    columns = result.columns()
    columns["delay_s"] = schedule.at(result.t_s)
    write_columns(snakemake.output[0], columns)
