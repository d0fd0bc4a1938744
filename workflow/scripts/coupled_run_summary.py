"""Rule coupled_run_summary: what a coupled model's runs show, as numbers (growth against the rightmost root, the
bounded cycle)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import read_columns, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.coupled_studies import result_from_columns, run_summary

with job(snakemake):
    s = snakemake.params.specs
    model = s["sheet_model"]
    names = model.file.model.dof_names
    runs = {}
    for path in snakemake.input.runs:
        kind = "contact" if path.endswith("run_contact.parquet") else "linear"
        contacts = [c.name for c in model.file.contacts] if kind == "contact" else ()
        runs[kind] = result_from_columns(read_columns(path), names, contacts)
    write_json(snakemake.output[0], run_summary(model, s["coupled"].runs, runs.get("linear"), runs.get("contact")))
