"""Rule disappearance_prediction: the fading envelope predicted from the frozen-delay growth rate (Sec. 4.2.2)."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

import numpy as np

from squeal_delay.io import read_columns, write_columns, write_csv, write_json
from squeal_delay.pipeline.jobs import job
from squeal_delay.simulation.studies import PREDICTION_COLUMNS, frozen_delay_prediction
from squeal_delay.stability.direct import minimum_destabilizing_delay

with job(snakemake):
    s = snakemake.params.specs
    mode, d = s["mode"], s["disappearance"]
    scenario = d.falling
    run = read_columns(snakemake.input[0])
    p = frozen_delay_prediction(
        mode,
        scenario.schedule,
        run["t_s"],
        run["x_m"],
        run["normal_force_N"],
        d.fade_thresholds_rel,
        d.bounded_window_s,
    )
    write_csv(snakemake.output.table, PREDICTION_COLUMNS, p["rows"])
    threshold = minimum_destabilizing_delay(mode)
    write_json(
        snakemake.output.summary,
        {
            "threshold_delay_s": threshold,
            "threshold_crossed_at_s": float(scenario.crossing_time_s(threshold)),
            "bounded_level_m": p["bounded_level_m"],
            "contact_last_opens_at_s": p["linear_from_s"],
            "rows": p["rows"],
        },
    )
    t_pred, a_pred = p["predicted_envelope"]
    t_sim, a_sim = p["simulated_envelope"]
    predicted = np.interp(t_sim, t_pred, a_pred, left=np.nan)  # NaN before the contact last opens
    write_columns(
        snakemake.output.envelopes, {"t_s": t_sim, "simulated_envelope_m": a_sim, "predicted_envelope_m": predicted}
    )
