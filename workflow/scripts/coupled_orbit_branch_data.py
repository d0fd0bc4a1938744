"""Rule coupled_orbit_branch_data: a coupled model's branches of limit cycles over the delay, their edges and
stability, and the orbit at the run delay beside the run with contact separation there."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import json
from pathlib import Path

from squeal_delay.io import write_columns, write_csv, write_json
from squeal_delay.orbits.coupled_studies import branch_columns, orbit_branch_study, run_check
from squeal_delay.pipeline.jobs import job, made_with

with job(snakemake):
    s = snakemake.params.specs
    item, spec = s["sheet_model"], s["coupled"].orbits
    rows, summary, waveform = orbit_branch_study(item, spec, progress=print)
    if snakemake.input.runs and "orbit" in summary:
        summary["run_check"] = run_check(summary["orbit"], json.loads(Path(snakemake.input.runs[0]).read_text()))
    write_csv(snakemake.output.table, branch_columns(summary["dof_names"], summary["contact_names"]), rows)
    write_json(snakemake.output.summary, summary)
    meta = made_with(snakemake.rule, dict(snakemake.wildcards.items()), s)
    write_columns(snakemake.output.waveform, waveform or {"t_s": []}, metadata=meta)
    print(f"{item.name}: {len(summary['branches'])} branches, band edges at {summary['band_edges_s']} s, stable "
          f"orbits over {summary['stable_delays_s']} s")  # fmt: skip
