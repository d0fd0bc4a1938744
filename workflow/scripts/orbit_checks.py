"""Rules orbit_checks_delay, orbit_checks_coupling: long simulations inside each bounded band, beside the orbits
(the dots of the branch figures)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import json
from pathlib import Path

from squeal_delay.io import write_csv
from squeal_delay.orbits.bands import CHECK_COLUMNS, band_checks
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    s = snakemake.params.specs
    o, sim = s["orbits"], s["simulation"]
    meta = json.loads(Path(snakemake.input.meta).read_text())
    rows = band_checks(
        s["mode"], o.contact, meta, o.check_points, o.check_dt_s, o.check_duration_s, sim.excitation, o.delay_s
    )
    write_csv(snakemake.output[0], CHECK_COLUMNS, rows)
