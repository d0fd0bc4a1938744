"""Rule amplitude_vs_preload: the limit-cycle amplitude against the preload N0 (paper Fig. 17)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.studies import AMPLITUDE_COLUMNS, amplitude_vs_preload

with job(snakemake):
    s = snakemake.params.specs
    sim = s["simulation"]
    pre = sim.preload
    rows = amplitude_vs_preload(
        s["mode"],
        sim.contact.delay_s,
        pre.normal_forces_N,
        pre.duration_s,
        pre.settle_s,
        sim.dt_s,
        sim.history,
        sim.excitation,
        sim.contact.contact,
    )
    write_csv(snakemake.output[0], AMPLITUDE_COLUMNS, rows)
