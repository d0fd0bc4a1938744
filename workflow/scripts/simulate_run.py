"""Rules simulate_linear, simulate_contact: one run of Eq. (1) stored as Parquet (t_s, x_m, v_m_s, a_m_s2[, N]).

The run's values come in its spec (``params.specs["run"]``), never from its file name; the file records them in its
metadata.
"""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.simulate import simulate
from squeal_delay.simulation.studies import run_metadata

with job(snakemake):
    s = snakemake.params.specs
    mode, sim, run = s["mode"], s["simulation"], s["run"]
    result = simulate(mode, run.delay_s, run.duration_s, sim.dt_s, sim.history, sim.excitation, run.contact)
    result.require_finite()  # never write NaN or inf as a result
    metadata = run_metadata(run.name, mode, run.delay_s, run.duration_s, sim.excitation, run.contact, result)
    write_columns(snakemake.output[0], result.columns(), metadata=metadata)
    print(f"run {run.name}: {result.settings['steps']} steps, max |x| = {metadata['max_abs_x_m']:.6g} m")
