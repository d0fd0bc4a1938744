"""Rule scorecard: each claim of the paper against the results (status computed, never typed)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv
from squeal_delay.pipeline.jobs import job
from squeal_delay.pipeline.scorecard import RESULT_KEYS, SCORECARD_COLUMNS, evaluate_claims, read_claims

with job(snakemake):
    paths = {key: getattr(snakemake.input, key) for key in RESULT_KEYS}
    rows = evaluate_claims(read_claims(snakemake.input.claims), paths, snakemake.params.specs["mode"])
    write_csv(snakemake.output[0], SCORECARD_COLUMNS, rows)
    for row in rows:
        print(row["claim_id"], row["status"])
