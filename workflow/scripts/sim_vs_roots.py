"""Rule sim_vs_roots: simulated frequency (PSD peak, fit) of linear runs beside the rightmost root (Sec. 4.1)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.studies import SIM_VS_ROOTS_COLUMNS, sim_vs_roots

with job(snakemake):
    s = snakemake.params.specs
    sim = s["simulation"]
    lin = sim.linear
    rows = sim_vs_roots(s["mode"], lin.table_delays_s, lin.table_duration_s, lin.fit_window_s, sim.dt_s, sim.excitation)
    write_csv(snakemake.output[0], SIM_VS_ROOTS_COLUMNS, rows)
