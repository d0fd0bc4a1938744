"""Rules orbit_branch_delay, orbit_branch_coupling: the branches of periodic orbits at the configured mode and
contact, as evenly spaced orbits (CSV) and a description of each branch (JSON)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.errors import InputError
from squeal_delay.io import write_csv, write_json
from squeal_delay.orbits.bands import branch_meta, branch_rows
from squeal_delay.orbits.continuation import coupling_branches, orbit_branches
from squeal_delay.orbits.points import BRANCH_COLUMNS, check_orbit_coupling
from squeal_delay.pipeline.jobs import job

with job(snakemake):
    s = snakemake.params.specs
    o, mode = s["orbits"], s["mode"]
    if s["parameter"] == "delay":
        within = (o.delay_from_s, o.delay_to_s)
        try:
            check_orbit_coupling(mode)
            branches = orbit_branches(mode, o.contact, *within, progress=print)
        except InputError as err:  # a mode outside the orbit solver's domain: no branch, and the log says why
            print(f"no branches in delay: {err}")
            branches = []
    else:
        within = (o.coupling_from, o.coupling_to)
        try:
            branches = coupling_branches(mode, o.contact, o.delay_s, *within, progress=print)
        except InputError as err:
            print(f"no branches in k_n: {err}")
            branches = []
    rows = branch_rows(branches, mode, o.contact, o.points, within)
    write_csv(snakemake.output.table, (*BRANCH_COLUMNS, "coupling_per_s2", "branch"), rows)
    write_json(snakemake.output.meta, branch_meta(branches, mode))
