"""Rules fig_campaign, fig_campaign_drops: event frequency by recording with the mode sheet's onset
frequencies; the distribution of frequency drops."""

from squeal_delay.pipeline.warm import hand_over

hand_over()  # the job goes on in a warm worker, which has made the imports below already

from squeal_delay.campaign.recordings import read_campaign_table
from squeal_delay.pipeline.jobs import job
from squeal_delay.plotting.signals import plot_campaign_drops, plot_campaign_frequency
from squeal_delay.plotting.style import save_figure
from squeal_delay.stability.modesheet import propensity_table, read_mode_sheet

with job(snakemake):
    events = read_campaign_table(snakemake.input.events)
    if snakemake.params.kind == "frequency":
        fig = plot_campaign_frequency(events, propensity_table(read_mode_sheet(snakemake.input.mode_sheet)))
    else:
        fig = plot_campaign_drops(events)
    save_figure(fig, *snakemake.output)
