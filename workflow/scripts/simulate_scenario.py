"""Rules simulate_disappearance, simulate_delay_rising: a run with a ramped delay and contact separation."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.simulate import simulate

with job(snakemake):
    s = snakemake.params.specs
    sc, sim = s["scenario"], s["simulation"]
    result = simulate(s["mode"], sc.schedule, sc.duration_s, sim.dt_s, sim.history, sc.excitation, sim.contact.contact)
    result.require_finite()  # never write NaN or inf as a result
    columns = result.columns()
    columns["delay_s"] = sc.schedule.at(result.t_s)
    write_columns(snakemake.output[0], columns)
