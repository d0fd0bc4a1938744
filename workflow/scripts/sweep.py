"""Rule sweep: tau* and the onset frequency over one parameter (paper Sec. 3.2-3.4, Figs 7-10)."""

from squeal_delay.io import redirect_output, write_csv, write_json
from squeal_delay.sensitivity import SWEEP_COLUMNS, SWEEP_PARAMETERS, sweep, sweep_summary, sweep_values
from squeal_delay.tables import rows_from_columns

with redirect_output(snakemake.log[0]):
    s = snakemake.params.specs
    spec, base = s["sweep"], s["mode"]
    data = sweep(spec.parameter, sweep_values(spec), base)
    column = SWEEP_PARAMETERS[spec.parameter][2]
    write_csv(snakemake.output.csv, (column, *SWEEP_COLUMNS), rows_from_columns(data))
    summary = sweep_summary(spec, base, data)
    write_json(snakemake.output.json, summary)
    print(summary["trend"]["breaks"], summary["trend"]["violations"])
