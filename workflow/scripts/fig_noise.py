"""Rules fig_noise_matrix, fig_occurrence: the noise test's noise matrix with the modes' onset frequencies, and
its occurrence by recording and by the test's conditions."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.noise_test import gather_application_tables, read_occurrence_table, test_band_hz
from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.noise import plot_noise_matrix, plot_occurrence
from squeal_delay.plotting.style import save_figure
from squeal_delay.stability.modesheet import propensity_table, read_mode_sheet

with job(snakemake):
    noise = snakemake.params.specs["campaign"].noise
    rows = gather_application_tables([snakemake.input.applications])
    occurrence = read_occurrence_table(snakemake.input.occurrence)
    if snakemake.params.kind == "matrix":
        table = propensity_table(read_mode_sheet(snakemake.input.mode_sheet))
        modes = {m: f for m, f in zip(table["mode"], table["onset_freq_hz"]) if f == f}
        fig = plot_noise_matrix(
            rows, occurrence, noise.threshold_dBA, test_band_hz(rows, noise), "noise matrix of the test", modes=modes
        )
    else:
        fig = plot_occurrence(occurrence, "occurrence of squeal over the test")
    save_figure(fig, *snakemake.output)
