"""Rule coupled_run: one time run of a coupled model (linear, or with contact separation at its contacts)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_columns
from squeal_delay.pipeline.jobs import job, made_with
from squeal_delay.simulation.coupled_studies import model_run

with job(snakemake):
    s = snakemake.params.specs
    model, kind = s["sheet_model"], s["kind"]
    result = model_run(model, s["coupled"].runs, kind)
    names = [c.name for c in model.file.contacts] if kind == "contact" else ()
    meta = made_with(snakemake.rule, dict(snakemake.wildcards.items()), s)
    write_columns(snakemake.output[0], result.columns(names), metadata=meta)
    print(f"{model.name} ({kind}): {len(result.t_s)} steps")
