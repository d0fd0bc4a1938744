"""Rule table1_vs_paper: the computed Table 1 and (omega, T) pairs beside the paper's printed values."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.pipeline.paper import (
    PAIR_COMPARISON_COLUMNS,
    TABLE1_COMPARISON_COLUMNS,
    compare_rekasius_pairs,
    compare_table1,
    read_rekasius_pairs,
    read_table1,
)
from squeal_delay.stability.direct import analyse

with job(snakemake):
    s = snakemake.params.specs
    analysis = analyse(s["mode"], s["stability"].tau_max_s)
    rows = compare_table1(analysis, read_table1(snakemake.input.table1))
    write_csv(snakemake.output.table1, TABLE1_COMPARISON_COLUMNS, rows)
    pairs = compare_rekasius_pairs(analysis, read_rekasius_pairs(snakemake.input.pairs))
    write_csv(snakemake.output.pairs, PAIR_COMPARISON_COLUMNS, pairs)
    for row in rows:
        print(row["status"], row.get("note", ""))
