"""Rule onset_frequency_vs_delay: the rightmost root followed over the delay (paper Sec. 4.1, Fig. 14)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.io import write_csv, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.stability.sensitivity import linear_fit, rightmost_root_along_delay
from squeal_delay.stability.tables import rows_from_columns

with job(snakemake):
    s = snakemake.params.specs
    onset = s["onset"]
    data = rightmost_root_along_delay(s["mode"], onset.start_s, onset.stop_s, onset.points)
    write_csv(snakemake.output.csv, ("delay_s", "freq_hz", "growth_rate_1_s"), rows_from_columns(data))
    write_json(
        snakemake.output.json,
        {
            "delay_s": [float(data["delay_s"][0]), float(data["delay_s"][-1])],
            "freq_hz": [float(data["freq_hz"][0]), float(data["freq_hz"][-1])],
            "max_growth_rate_1_s": float(data["growth_rate_1_s"].max()),
            "linear_fit_freq_hz_vs_delay_s": linear_fit(data["delay_s"], data["freq_hz"]),
        },
    )
